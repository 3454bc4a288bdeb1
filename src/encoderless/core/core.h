// Everything in core/: status, angles, time, numeric helpers, containers, statistics, CRCs.
#ifndef ENCODERLESS_CORE_CORE_H
#define ENCODERLESS_CORE_CORE_H

#include "angle.h"
#include "crc.h"
#include "flash_string.h"
#include "line_fit.h"
#include "numeric.h"
#include "ring_buffer.h"
#include "stats.h"
#include "status.h"
#include "timing.h"

#endif  // ENCODERLESS_CORE_CORE_H
