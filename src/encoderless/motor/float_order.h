// Float comparisons as integer comparisons. avr-gcc turns every float comparison into a library
// call (about 60 cycles, plus the register moves around it: ~20 bytes a site). For IEEE singles
// that are not NaN, when at least one of the two is >= +0, the bit patterns read as int32_t are
// in the same order as the values (a negative value reads as a negative integer), so a few integer
// instructions do. The motor and motion code compare magnitudes, rates and times this way.
#ifndef ENCODERLESS_MOTOR_FLOAT_ORDER_H
#define ENCODERLESS_MOTOR_FLOAT_ORDER_H

#include <stdint.h>
#include <string.h>

#if defined(__GNUC__)
#define ENCODERLESS_ORDER_INLINE __attribute__((always_inline)) inline
#else
#define ENCODERLESS_ORDER_INLINE inline
#endif

namespace encoderless {

/// The bit pattern of f.
ENCODERLESS_ORDER_INLINE int32_t floatBits(float f) {
  int32_t b;
  memcpy(&b, &f, sizeof b);
  return b;
}

/// a < b, for a or b >= +0 (not -0) and neither NaN.
ENCODERLESS_ORDER_INLINE bool orderedLess(float a, float b) { return floatBits(a) < floatBits(b); }

/// f > 0 and finite (false for +-0, negatives, infinities and NaN).
ENCODERLESS_ORDER_INLINE bool positiveFinite(float f) { return floatBits(f) > 0 && floatBits(f) < 0x7F800000L; }

/// The larger / smaller of two values of which one is >= +0 (neither NaN).
ENCODERLESS_ORDER_INLINE float orderedMax(float a, float b) { return orderedLess(a, b) ? b : a; }
ENCODERLESS_ORDER_INLINE float orderedMin(float a, float b) { return orderedLess(b, a) ? b : a; }

}  // namespace encoderless

#endif  // ENCODERLESS_MOTOR_FLOAT_ORDER_H
