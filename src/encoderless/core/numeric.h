// Small numeric helpers that AVR lacks without the C++ standard library.
#ifndef ENCODERLESS_CORE_NUMERIC_H
#define ENCODERLESS_CORE_NUMERIC_H

#include <math.h>
#include <stdint.h>
#include <string.h>

namespace encoderless {

/// v limited to [lo, hi] (lo <= hi is the caller's job).
template <typename T>
constexpr T clamp(T v, T lo, T hi) {
  return v < lo ? lo : (hi < v ? hi : v);
}

template <typename T>
constexpr T minOf(T a, T b) {
  return b < a ? b : a;
}

template <typename T>
constexpr T maxOf(T a, T b) {
  return a < b ? b : a;
}

// Float versions, out of line on AVR, where each comparison is a library call plus moves:
// ~30-50 bytes at every use inlined.
#if defined(__AVR__)
#define ENCODERLESS_AVR_NOINLINE __attribute__((noinline))
#else
#define ENCODERLESS_AVR_NOINLINE
#endif
// For helpers of a few instructions, which a call would only make bigger (and which must stay
// inlined in a -fno-inline build too, or its size attribution is misleading).
#define ENCODERLESS_ALWAYS_INLINE __attribute__((always_inline))
ENCODERLESS_AVR_NOINLINE constexpr float clamp(float v, float lo, float hi) {
  return v < lo ? lo : (hi < v ? hi : v);
}
ENCODERLESS_AVR_NOINLINE constexpr float minOf(float a, float b) { return b < a ? b : a; }
ENCODERLESS_AVR_NOINLINE constexpr float maxOf(float a, float b) { return a < b ? b : a; }

template <typename T>
ENCODERLESS_ALWAYS_INLINE constexpr T absOf(T v) {
  return v < T(0) ? -v : v;
}

/// |v| for float by clearing the sign bit (one instruction on AVR; the comparison above is a
/// library call there). Unlike it, gives +0 for -0 and a positive NaN for a negative one.
ENCODERLESS_ALWAYS_INLINE constexpr float absOf(float v) { return __builtin_fabsf(v); }

/// -1, 0 or +1.
template <typename T>
constexpr int signOf(T v) {
  return (T(0) < v) - (v < T(0));
}

/// The bits of an IEEE single as an integer. For two floats that are not NaN, |a| < |b| exactly
/// when (bitsOf(a) & 0x7FFFFFFF) < (bitsOf(b) & 0x7FFFFFFF) (+inf is the largest): magnitude
/// tests and sign tests become integer operations, where on AVR each float comparison is a
/// library call plus register moves.
ENCODERLESS_ALWAYS_INLINE inline uint32_t bitsOf(float v) {
  static_assert(sizeof(float) == 4, "bitsOf assumes IEEE single precision");
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  return bits;
}

/// bitsOf(|v|): orders non-NaN floats by magnitude; >= 0x7F800000 for inf and NaN.
ENCODERLESS_ALWAYS_INLINE inline uint32_t magnitudeBits(float v) { return bitsOf(v) & 0x7FFFFFFFUL; }

/// v > 0 and finite (not NaN, not +inf), as one integer comparison.
ENCODERLESS_ALWAYS_INLINE inline bool isPositiveFinite(float v) { return bitsOf(v) - 1u < 0x7F7FFFFFUL; }

/// False for NaN and +-inf. A test of the exponent bits (all ones only for NaN and inf): on AVR
/// isnan() and isinf() are two library calls. Not inlined there: one call is smaller than the test.
ENCODERLESS_AVR_NOINLINE inline bool isFiniteF(float v) { return magnitudeBits(v) < 0x7F800000UL; }

/// The bits of f read as a signed integer. For two non-NaN floats of which at least one is >= +0
/// these integers are in the same order as the values (a negative value reads as a negative
/// integer), so comparisons of magnitudes, rates and times need no float library call.
ENCODERLESS_ALWAYS_INLINE inline int32_t floatBits(float f) {
  int32_t b;
  memcpy(&b, &f, sizeof b);
  return b;
}

/// a < b, for a or b >= +0 (not -0) and neither NaN.
ENCODERLESS_ALWAYS_INLINE inline bool orderedLess(float a, float b) { return floatBits(a) < floatBits(b); }

/// The larger / smaller of two values of which one is >= +0 (neither NaN).
ENCODERLESS_ALWAYS_INLINE inline float orderedMax(float a, float b) { return orderedLess(a, b) ? b : a; }
ENCODERLESS_ALWAYS_INLINE inline float orderedMin(float a, float b) { return orderedLess(b, a) ? b : a; }

/// x + x to the bit: for a normal value short of overflow one integer addition to the exponent,
/// where a float addition is a library call on AVR.
ENCODERLESS_AVR_NOINLINE inline float twice(float x) {
  if (magnitudeBits(x) - 0x00800000UL >= 0x7E800000UL) return x + x;  // 0, subnormal, huge, inf, NaN
  const uint32_t b = bitsOf(x) + 0x00800000UL;
  float r;
  memcpy(&r, &b, sizeof r);
  return r;
}

/// Linear interpolation from a (t = 0) to b (t = 1).
constexpr float lerp(float a, float b, float t) { return a + (b - a) * t; }

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_NUMERIC_H
