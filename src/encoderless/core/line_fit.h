// Incremental least-squares line y = slope*x + intercept with its RMS residual. Sums are kept
// about the first x and y so float precision survives large offsets (microsecond stamps, pulses).
#ifndef ENCODERLESS_CORE_LINE_FIT_H
#define ENCODERLESS_CORE_LINE_FIT_H

#include <math.h>
#include <stdint.h>

namespace encoderless {

class LineFit {
 public:
  void reset() {
    n_ = 0;
    sx_ = sy_ = sxx_ = sxy_ = syy_ = 0.0f;
  }
  void add(float x, float y) {
    if (n_ == 0) {
      x0_ = x;
      y0_ = y;
    }
    const float dx = x - x0_, dy = y - y0_;
    ++n_;
    sx_ += dx;
    sy_ += dy;
    sxx_ += dx * dx;
    sxy_ += dx * dy;
    syy_ += dy * dy;
  }
  uint16_t count() const { return n_; }
  /// False with fewer than two points or all x equal.
  bool valid() const { return n_ >= 2 && denom() > 1e-12f * float(n_) * float(n_); }
  float slope() const { return valid() ? (float(n_) * sxy_ - sx_ * sy_) / denom() : 0.0f; }
  float intercept() const {
    // y = y0 + b*(x - x0) + a'  ->  intercept at x = 0
    const float b = slope();
    const float a = n_ ? (sy_ - b * sx_) / float(n_) : 0.0f;
    return y0_ + a - b * x0_;
  }
  float predict(float x) const {
    const float b = slope();
    const float a = n_ ? (sy_ - b * sx_) / float(n_) : 0.0f;
    return y0_ + a + b * (x - x0_);
  }
  /// Root-mean-square of the vertical residuals (same unit as y).
  float residualRms() const {
    if (n_ < 2) return 0.0f;
    const float b = slope();
    const float nn = float(n_);
    // SSE = Syy - b*Sxy - a*Sy with centred sums
    const float syyc = syy_ - sy_ * sy_ / nn;
    const float sxyc = sxy_ - sx_ * sy_ / nn;
    float sse = syyc - b * sxyc;
    if (sse < 0.0f) sse = 0.0f;
    return sqrtf(sse / nn);
  }

 private:
  float denom() const { return float(n_) * sxx_ - sx_ * sx_; }
  uint16_t n_ = 0;
  float x0_ = 0.0f, y0_ = 0.0f;
  float sx_ = 0.0f, sy_ = 0.0f, sxx_ = 0.0f, sxy_ = 0.0f, syy_ = 0.0f;
};

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_LINE_FIT_H
