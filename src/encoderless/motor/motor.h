// Everything in motor/: servo maps, the sweep fit, the two-motor mixer.
#ifndef ENCODERLESS_MOTOR_MOTOR_H
#define ENCODERLESS_MOTOR_MOTOR_H

#include "mixer.h"
#include "servo_map.h"
#include "sweep_fit.h"

#endif  // ENCODERLESS_MOTOR_MOTOR_H
