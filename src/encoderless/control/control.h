// Everything in control/: the PID, the tuning rules and the two auto-tuners.
#ifndef ENCODERLESS_CONTROL_CONTROL_H
#define ENCODERLESS_CONTROL_CONTROL_H

#include "pid.h"
#include "relay_autotuner.h"
#include "tuning_rules.h"
#include "ultimate_gain_search.h"

#endif  // ENCODERLESS_CONTROL_CONTROL_H
