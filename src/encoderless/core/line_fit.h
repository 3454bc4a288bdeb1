// Incremental least-squares line y = slope*x + intercept with its RMS residual, in float.
// Precision: values are first shifted by the first point (exact in float for stamps of similar
// size, e.g. micros() near 4e9 or pulses near 1500), then the means and the x co-moment are
// updated the Welford way, and the slope and the residual sum of squares as in recursive least
// squares (the sum only ever adds non-negative terms, so a near-perfect fit does not lose it to
// cancellation). With k = n/(n+1), the a-priori residual e of the new point and the co-moments
// before and after it, the updates are Sxx' = Sxx + k du^2, slope' = slope + k du e / Sxx' and
// SSE' = SSE + k e^2 Sxx / Sxx': two divisions per point.
#ifndef ENCODERLESS_CORE_LINE_FIT_H
#define ENCODERLESS_CORE_LINE_FIT_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "numeric.h"

namespace encoderless {

class LineFit {
 public:
  LineFit() { reset(); }
  /// Forget every point.
  void reset() { memset(static_cast<void*>(this), 0, sizeof *this); }  // all zero: one call, not a store per byte

  /// Add one point (any units; x need not be sorted). Up to 65535 points.
  void add(float x, float y) {
    if (n_ == 0) {
      x0_ = x;
      y0_ = y;
    }
    const float r = 1.0f / float(uint16_t(n_ + 1u));  // 1/(n+1); k = 1 - r
    const float k = 1.0f - r;
    const float du = (x - x0_) - mx_, dv = (y - y0_) - my_;
    const float e = dv - slope_ * du;  // a-priori residual (the slope is 0 while all x are equal)
    const float kdu = k * du;
    const float cxx = cxx_ + kdu * du;
    // All x equal so far (cxx = 0): the best "line" is the mean, and e^2 k is the spread it adds.
    const bool spread = bitsOf(cxx) != 0;  // cxx >= 0
    const float g = spread ? 1.0f / cxx : 0.0f;
    const float t = k * e * (spread ? cxx_ * g : 1.0f);
    sse_ += t * e;
    slope_ += kdu * e * g;
    cxx_ = cxx;
    mx_ += du * r;
    my_ += dv * r;
    if (n_ < 0xFFFFu) ++n_;
  }

  ENCODERLESS_ALWAYS_INLINE uint16_t count() const { return n_; }
  /// False with fewer than two points or all x equal (then slope() is 0).
  ENCODERLESS_ALWAYS_INLINE bool valid() const { return bitsOf(cxx_) != 0; }  // cxx_ >= 0
  /// dy/dx; 0 when !valid().
  ENCODERLESS_ALWAYS_INLINE float slope() const { return slope_; }
  /// y at x = 0 (far outside the data when x carries a large offset; prefer predict()).
  float intercept() const { return predict(0.0f); }
  /// Fitted y at x.
  float predict(float x) const { return y0_ + my_ + slope_ * ((x - x0_) - mx_); }
  /// Mean of the x and y values added so far.
  ENCODERLESS_ALWAYS_INLINE float meanX() const { return x0_ + mx_; }
  ENCODERLESS_ALWAYS_INLINE float meanY() const { return y0_ + my_; }
  /// Root-mean-square of the vertical residuals (same unit as y, n in the denominator); 0 with
  /// fewer than three points.
  float residualRms() const { return n_ >= 3 ? sqrtf(sse_ / float(n_)) : 0.0f; }

 private:
  // Plain scalars, all zero after reset() (trivially copyable: SelfCalibration keeps one in a union).
  uint16_t n_;
  float x0_, y0_;  // first point (shift)
  float mx_, my_;  // means of the shifted values
  float cxx_;      // centred co-moment of x (> 0 once two x differ)
  float slope_;    // of the current fit (0 while all x are equal)
  float sse_;      // residual sum of squares of the current fit
};

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_LINE_FIT_H
