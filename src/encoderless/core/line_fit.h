// Incremental least-squares line y = slope*x + intercept with its RMS residual, in float.
// Precision: values are first shifted by the first point (exact in float for stamps of similar
// size, e.g. micros() near 4e9 or pulses near 1500), then means and co-moments are updated the
// Welford way, and the residual sum of squares is updated as in recursive least squares (it only
// ever adds non-negative terms, so a near-perfect fit does not lose it to cancellation).
#ifndef ENCODERLESS_CORE_LINE_FIT_H
#define ENCODERLESS_CORE_LINE_FIT_H

#include <math.h>
#include <stdint.h>

namespace encoderless {

class LineFit {
 public:
  /// Forget every point.
  void reset() {
    n_ = 0;
    x0_ = y0_ = mx_ = my_ = cxx_ = cxy_ = sse_ = 0.0f;
  }

  /// Add one point (any units; x need not be sorted). Up to 65535 points.
  void add(float x, float y) {
    if (n_ == 0) {
      x0_ = x;
      y0_ = y;
    }
    const float u = x - x0_, v = y - y0_;
    if (n_ >= 2 && cxx_ > 0.0f) {
      // A-priori error against the fit of the previous points, and the new point's leverage.
      const float du = u - mx_;
      const float e = v - (my_ + (cxy_ / cxx_) * du);
      sse_ += e * e / (1.0f + 1.0f / float(n_) + du * du / cxx_);
    } else if (n_ >= 1 && cxx_ <= 0.0f && u == mx_) {
      // All x equal so far: the best "line" is the mean, the residual is the spread of y.
      const float dv = v - my_;
      sse_ += dv * dv * float(n_) / float(n_ + 1);
    }
    if (n_ < 0xFFFFu) ++n_;
    const float du = u - mx_, dv = v - my_;
    mx_ += du / float(n_);
    my_ += dv / float(n_);
    cxx_ += du * (u - mx_);
    cxy_ += du * (v - my_);
  }

  uint16_t count() const { return n_; }
  /// False with fewer than two points or all x equal (then slope() is 0).
  bool valid() const { return n_ >= 2 && cxx_ > 0.0f; }
  /// dy/dx; 0 when !valid().
  float slope() const { return valid() ? cxy_ / cxx_ : 0.0f; }
  /// y at x = 0 (far outside the data when x carries a large offset; prefer predict()).
  float intercept() const { return predict(0.0f); }
  /// Fitted y at x.
  float predict(float x) const { return y0_ + my_ + slope() * ((x - x0_) - mx_); }
  /// Mean of the x and y values added so far.
  float meanX() const { return x0_ + mx_; }
  float meanY() const { return y0_ + my_; }
  /// Root-mean-square of the vertical residuals (same unit as y, n in the denominator); 0 with
  /// fewer than three points.
  float residualRms() const { return n_ >= 3 ? sqrtf(sse_ / float(n_)) : 0.0f; }

 private:
  uint16_t n_ = 0;
  float x0_ = 0.0f, y0_ = 0.0f;  // first point (shift)
  float mx_ = 0.0f, my_ = 0.0f;  // means of the shifted values
  float cxx_ = 0.0f, cxy_ = 0.0f;  // centred co-moments
  float sse_ = 0.0f;             // residual sum of squares of the current fit
};

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_LINE_FIT_H
