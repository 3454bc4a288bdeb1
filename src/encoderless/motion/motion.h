// The motion planner and what it needs: segments, the linear speed model, blocking wrappers.
#ifndef ENCODERLESS_MOTION_MOTION_H
#define ENCODERLESS_MOTION_MOTION_H

#include "blocking.h"
#include "planner.h"
#include "segment.h"
#include "speed_model.h"

#endif  // ENCODERLESS_MOTION_MOTION_H
