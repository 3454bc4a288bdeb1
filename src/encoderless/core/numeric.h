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
ENCODERLESS_AVR_NOINLINE constexpr float clamp(float v, float lo, float hi) {
  return v < lo ? lo : (hi < v ? hi : v);
}
ENCODERLESS_AVR_NOINLINE constexpr float minOf(float a, float b) { return b < a ? b : a; }
ENCODERLESS_AVR_NOINLINE constexpr float maxOf(float a, float b) { return a < b ? b : a; }

template <typename T>
constexpr T absOf(T v) {
  return v < T(0) ? -v : v;
}

/// |v| for float by clearing the sign bit (one instruction on AVR; the comparison above is a
/// library call there). Unlike it, gives +0 for -0 and a positive NaN for a negative one.
constexpr float absOf(float v) { return __builtin_fabsf(v); }

/// -1, 0 or +1.
template <typename T>
constexpr int signOf(T v) {
  return (T(0) < v) - (v < T(0));
}

/// False for NaN and +-inf. A test of the exponent bits (all ones only for NaN and inf): on AVR
/// isnan() and isinf() are two library calls. Not inlined there: one call is smaller than the test.
#if defined(__AVR__)
__attribute__((noinline))
#endif
inline bool isFiniteF(float v) {
  static_assert(sizeof(float) == 4, "isFiniteF assumes IEEE single precision");
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  return (bits & 0x7F800000UL) != 0x7F800000UL;
}

/// Linear interpolation from a (t = 0) to b (t = 1).
constexpr float lerp(float a, float b, float t) { return a + (b - a) * t; }

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_NUMERIC_H
