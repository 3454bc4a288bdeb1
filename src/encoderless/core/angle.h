// Angles: conversions, wrapping to (-180, 180] and a continuous unwrapper. Counter-clockwise is
// positive seen from above; yaw in the public API is continuous (three left turns read 1080 deg).
#ifndef ENCODERLESS_CORE_ANGLE_H
#define ENCODERLESS_CORE_ANGLE_H

#include <math.h>

#include "numeric.h"

namespace encoderless {

constexpr float kPi = 3.14159265358979f;
constexpr float kTwoPi = 6.28318530717959f;
constexpr float kDegPerRad = 57.2957795130823f;
constexpr float kRadPerDeg = 0.0174532925199433f;

ENCODERLESS_ALWAYS_INLINE constexpr float degToRad(float deg) { return deg * kRadPerDeg; }
ENCODERLESS_ALWAYS_INLINE constexpr float radToDeg(float rad) { return rad * kDegPerRad; }

/// deg wrapped to (-180, 180]; +180 stays +180 and -180 becomes +180. |deg| < 180 (the usual
/// case: a heading error or a change between two samples) is returned as it is, without fmodf.
#if defined(__AVR__)
__attribute__((noinline))
#endif
inline float wrapDeg180(float deg) {
  if (magnitudeBits(deg) < 0x43340000UL) return deg;  // the bits of 180.0f
  float w = fmodf(deg, 360.0f);  // (-360, 360)
  const uint32_t m = magnitudeBits(w);
  if (m >= 0x43340000UL) {  // |w| >= 180: w > 180 or w <= -180 (w = +180 stays)
    if (bitsOf(w) >> 31) w += 360.0f;
    else if (m != 0x43340000UL) w -= 360.0f;
  }
  return w;
}

/// rad wrapped to (-pi, pi].
inline float wrapRadPi(float rad) {
  float w = fmodf(rad, kTwoPi);
  if (w > kPi) w -= kTwoPi;
  if (w <= -kPi) w += kTwoPi;
  return w;
}

/// Shortest signed difference a - b in degrees, in (-180, 180].
inline float angleDiffDeg(float a, float b) { return wrapDeg180(a - b); }

/// Turns a wrapped angle stream (e.g. a DMP yaw in (-180, 180]) into a continuous one, assuming
/// successive samples differ by less than 180 deg.
class AngleUnwrapper {
 public:
  /// Forget history; the next sample is taken as it is.
  void reset() { started_ = false; }

  /// Feed a wrapped angle in degrees; returns the continuous angle in degrees.
  float update(float wrappedDeg) {
    if (!started_) {
      started_ = true;
      last_ = wrappedDeg;
      continuous_ = wrappedDeg;
      return continuous_;
    }
    continuous_ += angleDiffDeg(wrappedDeg, last_);
    last_ = wrappedDeg;
    return continuous_;
  }

  float value() const { return continuous_; }

 private:
  bool started_ = false;
  float last_ = 0.0f;
  float continuous_ = 0.0f;
};

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_ANGLE_H
