// Small numeric helpers that AVR lacks without the C++ standard library.
#ifndef ENCODERLESS_CORE_NUMERIC_H
#define ENCODERLESS_CORE_NUMERIC_H

#include <math.h>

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

template <typename T>
constexpr T absOf(T v) {
  return v < T(0) ? -v : v;
}

/// -1, 0 or +1.
template <typename T>
constexpr int signOf(T v) {
  return (T(0) < v) - (v < T(0));
}

/// False for NaN and +-inf (works on AVR's float, where isfinite is a macro).
inline bool isFiniteF(float v) { return !isnan(v) && !isinf(v); }

/// Linear interpolation from a (t = 0) to b (t = 1).
constexpr float lerp(float a, float b, float t) { return a + (b - a) * t; }

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_NUMERIC_H
