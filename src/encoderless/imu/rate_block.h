// Sums of integer rate samples (gyro LSB, or milli-deg/s in DMP mode) relative to a reference, for
// the block statistics of the rest calibration and the zero-velocity update. Integer sums cost two
// additions and one 16x16 multiplication per sample on the AVR, where float statistics cost several
// library calls per sample; the floats are taken once per block.
#ifndef ENCODERLESS_IMU_RATE_BLOCK_H
#define ENCODERLESS_IMU_RATE_BLOCK_H

#include <stdint.h>

#include "../core/numeric.h"

namespace encoderless {

struct RateBlock {
  int32_t sum = 0;     ///< of (x - ref)
  uint32_t sumSq = 0;  ///< of (x - ref)^2, saturating (a saturated block reads as moving)
  uint16_t n = 0;      ///< samples
  int16_t ref = 0;     ///< the block's first sample: deviations from it keep the float variance exact

  ENCODERLESS_AVR_NOINLINE void clear() {
    sum = 0;
    sumSq = 0;
    n = 0;
  }
  /// Adds x; the first sample of a block becomes its reference.
  ENCODERLESS_ALWAYS_INLINE void add(int16_t x) {  // one caller per mode
    if (n == 0) ref = x;
    const int32_t d = int32_t(x) - ref;
    sum += d;
    const uint16_t a = uint16_t(d < 0 ? -d : d);  // |d| <= 65535
    const uint32_t sq = uint32_t(a) * a;
    sumSq = sumSq > 0xFFFFFFFFu - sq ? 0xFFFFFFFFu : sumSq + sq;
    ++n;
  }
  /// Mean rate (deg/s) and population variance ((deg/s)^2; may come out a rounding error below 0)
  /// of the block, with dpsPerCount deg/s per count; n must be > 0. The only float work of a block.
  ENCODERLESS_ALWAYS_INLINE void stats(float dpsPerCount, float& meanDps, float& varDps) const {
    const float fn = float(n), m = float(sum) / fn;  // counts above the reference
    meanDps = (m + float(ref)) * dpsPerCount;
    varDps = (float(sumSq) / fn - m * m) * (dpsPerCount * dpsPerCount);
  }
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_RATE_BLOCK_H
