// Everything in sense/: the Sharp IR model and its fits, the filtered reader, the fold-back
// plausibility check and the approach-speed estimator.
#ifndef ENCODERLESS_SENSE_SENSE_H
#define ENCODERLESS_SENSE_SENSE_H

#include "approach_speed.h"
#include "fold_back_guard.h"
#include "sharp_ir.h"
#include "sharp_ir_fit.h"
#include "sharp_ir_model.h"

#endif  // ENCODERLESS_SENSE_SENSE_H
