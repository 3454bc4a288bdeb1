// Speed toward (or away from) a wall from distance readings: the least-squares slope of distance
// against time over a sliding window, with its residual, rejected with a reason when the window
// has too few valid points or an outlier. How the thesis measured real linear speed (step E).
//
// Readings are first averaged into bins (100 ms by default: ~2.6 sensor measurements each); each
// bin then enters a streaming weighted line fit, so the estimator holds no buffer of bins and its
// size does not depend on how long the window is. Times enter the fit as seconds since the fit's
// first bin (wrap-safe and exact in float), never as raw microsecond stamps (a float has 24 bits:
// 16 s in µs).
//
// The window: a streaming fit cannot forget a single old bin, so two fits run side by side, the
// second started when the first covers half the window; when the first would cover more than the
// window, the second takes its place. The estimate always covers between half the window and all
// of it (a window longer than the run: the whole run).
//
// Pitfall (measured in the virtual robot): do not drop readings by their value near the noisy far
// end of a run (e.g. "valid only if < 40 cm"). Noise at 40 cm is ~2 cm per reading; keeping only
// those that read short pulls the far end of the line toward the wall and the slope down (-4 to
// -7 % at 5-10 cm/s). setStretch() admits the readings by time instead: from the first one inside
// the stretch on, whatever they read, until the run leaves it by its other end.
#ifndef ENCODERLESS_SENSE_APPROACH_SPEED_H
#define ENCODERLESS_SENSE_APPROACH_SPEED_H

#include <math.h>
#include <stdint.h>

#include "../core/numeric.h"
#include "../core/status.h"
#include "../core/timing.h"
#include "fold_back_guard.h"

namespace encoderless {

namespace detail {

/// Weighted least-squares line y = my + slope (x - mx), updated one point at a time the Welford
/// way (means and centred co-moments), with the weighted residual sum of squares updated as in
/// recursive least squares (only non-negative terms: a near-perfect fit keeps it).
struct ApproachFit {
  uint32_t t0Us;  // the first point's stamp: x = 0
  float lastX;    // x of the newest point, s
  float sw, mx, my, cxx, cxy, sse, worst;
  uint8_t n;
  bool outlier;  // a point's a-priori residual was beyond its limit
  bool on;       // collecting points (the second fit waits for half a window)

  /// Adds the point (tUs, y) with weight w = 1 / limit^2.
  ENCODERLESS_AVR_NOINLINE void add(uint32_t tUs, float y, float w) {
    if (n == 0) t0Us = tUs;
    const float x = elapsedS(tUs, t0Us);
    lastX = x;
    const float du = x - mx;
    if (n >= 2) {  // x grows with every bin, so cxx > 0 from the second point on
      // The residual against the fit of the points before it, and that fit's uncertainty there
      // (1 + w h, h its leverage): z is the residual's share of the weighted SSE, in limits^2.
      const float e = y - (my + cxy / cxx * du);
      const float z = w * e * e / (1.0f + w / sw + w * du * du / cxx);
      sse += z;
      // z, worst >= 0: their bits order like their values (integer compares, no library calls).
      if (magnitudeBits(e) > bitsOf(worst)) worst = absOf(e);
      if (bitsOf(z) > bitsOf(1.0f)) outlier = true;
    }
    sw += w;
    const float q = w / sw;
    mx += du * q;
    const float dv = y - my;
    my += dv * q;
    cxx += w * du * (x - mx);
    cxy += w * du * (y - my);
    if (n < 0xFFu) ++n;
  }
};

/// Everything of ApproachSpeed<N> that does not depend on N (one copy for every N). A template
/// only so that its static constants may be defined in this header.
template <typename = void>
class ApproachSpeedBase {
 public:
  static constexpr uint32_t kDefaultBinUs = 100000;
  static constexpr uint32_t kDefaultWindowUs = 3000000;
  static constexpr uint8_t kDefaultMinPoints = 8;

  /// Bin length, µs (> 0; up to 10 s). Takes effect at the next bin.
  void setBinUs(uint32_t binUs) { binUs_ = binUs > 0 ? binUs : 1; }
  /// Window length, µs: the estimate covers the last half window to whole window of bins.
  void setWindowUs(uint32_t windowUs) { windowUs_ = windowUs; }
  /// Fewest valid bins (>= 3) in the window for an estimate; fewer gives NotEnoughData.
  void setMinPoints(uint8_t n) { minPoints_ = n < 3 ? 3 : n; }
  /// Largest allowed |residual| of one bin at distance d: baseCm * (1 + (d / growthCm)^2); one bin
  /// beyond it rejects the window as Outliers. The Sharp's noise in cm grows as d^2 (its noise in
  /// volts is even, and dd/dv = d^2/K), so the limit does too. Defaults 2 cm and 30 cm (2.2 cm at
  /// 10 cm, 4 cm at 30, 5.6 at 40): 4-5 sigma of a 100 ms bin of GNBot-like readings (0.025 V) at
  /// 30-40 cm, and a floor nearer, where the noise is far smaller than anything else in the beam.
  /// A bin is checked when it arrives, against the fit of the bins before it, at its own distance,
  /// with the limit widened by that fit's own uncertainty there (so the first bins of a window,
  /// extrapolated from few points, are not rejected for the fit's scatter).
  void setResidualLimit(float baseCm, float growthCm = 30.0f) {
    limitBaseCm_ = baseCm;
    const float g = growthCm > 0.0f ? growthCm : 1.0f;
    limitInvGrowth2_ = 1.0f / (g * g);
  }
  /// The limit at a distance, cm (see setResidualLimit).
  ENCODERLESS_AVR_NOINLINE float residualLimitCm(float distanceCm) const {
    return limitBaseCm_ * (1.0f + distanceCm * distanceCm * limitInvGrowth2_);
  }

  /// Use only one stretch of the run, [nearCm, farCm]. motion Toward: readings count from the first
  /// valid one below farCm until the first valid one below nearCm (excluded, as is all after it);
  /// Away: from the first valid one above nearCm until the first above farCm. StillOrUnknown (the
  /// default): no stretch, every valid reading counts. Applies from the next add(); reset() rearms.
  void setStretch(float nearCm, float farCm, WallMotion motion) {
    // Toward compares negated distances, so both directions test "past an edge" the same way.
    toward_ = motion == WallMotion::Toward;
    enterCm_ = toward_ ? -farCm : nearCm;
    leaveCm_ = toward_ ? -nearCm : farCm;
    stretchOn_ = motion != WallMotion::StillOrUnknown;
    stretchState_ = kBefore;
  }
  /// True while readings are being admitted (always true without a stretch).
  bool inStretch() const { return !stretchOn_ || stretchState_ == kInside; }
  /// True once the run has left the stretch by its other end: no more readings count, and the
  /// estimate stays that of the stretch (its last windowUs: make the window hold the whole stretch).
  bool stretchDone() const { return stretchOn_ && stretchState_ == kAfter; }

  /// Forget all readings (e.g. when a new run starts).
  void reset() {
    stretchState_ = kBefore;
    binOpen_ = false;
    fit_[0] = fit_[1] = ApproachFit();
    fit_[0].on = true;
  }

  /// Feed one reading taken at tUs; valid = false for readings a sensor flagged (they still count
  /// as time passing). Returns true when a bin was closed and the estimate updated (O(1) floats).
  /// After a stretch is done (see setStretch) it ignores readings and keeps that estimate.
  ENCODERLESS_AVR_NOINLINE bool add(uint32_t tUs, float distanceCm, bool valid) {
    if (stretchDone()) return false;  // the stretch's estimate stays as it is
    valid = valid && isFiniteF(distanceCm) && admit(distanceCm);
    if (stretchDone()) {  // this reading left the stretch: close the last bin, then freeze
      if (!binOpen_) return false;
      closeBin();
      return true;
    }
    bool closed = false;
    if (binOpen_ && elapsedUs(tUs, binStartUs_) >= binUs_) {
      closeBin();
      closed = true;
    }
    if (!binOpen_) {
      binOpen_ = true;
      binStartUs_ = tUs;
      binValid_ = 0;
      binSumCm_ = 0.0f;
      binSumOffsetUs_ = 0;
    }
    if (valid && binValid_ < 0xFFu) {
      ++binValid_;
      binSumCm_ += distanceCm;
      binSumOffsetUs_ += elapsedUs(tUs, binStartUs_);
    }
    return closed;
  }

  /// Ok, NotEnoughData (fewer than minPoints valid bins in the window) or Outliers (a residual
  /// beyond the limit: something else than a wall at constant speed was seen).
  Status status() const {
    if (fit_[0].n < minPoints_) return Status::NotEnoughData;
    return fit_[0].outlier ? Status::Outliers : Status::Ok;
  }
  /// d(distance)/dt, cm/s: negative while approaching. NaN unless status() is Ok.
  float rangeRateCmPerS() const { return status() == Status::Ok ? slope() : NAN; }
  /// Speed toward the wall, cm/s (= -rangeRateCmPerS()): negative while moving away. NaN unless Ok.
  float approachSpeedCmPerS() const { return -rangeRateCmPerS(); }
  /// Weighted RMS of the residuals, cm, and the largest absolute residual of one bin against the
  /// fit of the bins before it, cm, and the slope's standard error, cm/s (NaN while fewer than
  /// minPoints valid bins; set also when the window was rejected as Outliers, to show why).
  float residualRmsCm() const { return enough() ? sqrtf(fit_[0].sse / fit_[0].sw) : NAN; }
  float worstResidualCm() const { return enough() ? fit_[0].worst : NAN; }
  float slopeStdErrCmPerS() const {
    return enough() ? sqrtf(fit_[0].sse / (float(fit_[0].n - 2) * fit_[0].cxx)) : NAN;
  }
  /// Valid bins in the window and their time span, s.
  uint8_t validPoints() const { return fit_[0].n; }
  float spanS() const { return fit_[0].lastX; }

 private:
  enum : uint8_t { kBefore = 0, kInside = 1, kAfter = 2 };

  bool enough() const { return fit_[0].n >= minPoints_; }
  float slope() const { return fit_[0].cxy / fit_[0].cxx; }

  /// The stretch gate for one valid reading: true if it counts.
  ENCODERLESS_AVR_NOINLINE bool admit(float cm) {
    if (!stretchOn_) return true;
    const float c = toward_ ? -cm : cm;
    if (stretchState_ == kBefore && c > enterCm_) stretchState_ = kInside;
    if (stretchState_ == kInside && c > leaveCm_) stretchState_ = kAfter;
    return stretchState_ == kInside;
  }

  ENCODERLESS_AVR_NOINLINE void closeBin() {
    binOpen_ = false;
    const uint32_t t = binValid_ > 0 ? binStartUs_ + binSumOffsetUs_ / binValid_ : binStartUs_;
    // The window: a fit whose first bin is more than a window old gives way to the younger one
    // (twice after a gap longer than the window); the younger one starts at half a window.
    for (uint8_t k = 0; k < 2; ++k) {
      if (fit_[0].n == 0 || elapsedUs(t, fit_[0].t0Us) <= windowUs_) break;
      fit_[0] = fit_[1];
      fit_[0].on = true;
      fit_[1] = ApproachFit();
    }
    if (!fit_[1].on && fit_[0].n > 0 && elapsedUs(t, fit_[0].t0Us) > windowUs_ / 2u) fit_[1].on = true;
    if (binValid_ == 0) return;
    const float cm = binSumCm_ / float(binValid_);
    const float l = residualLimitCm(cm);
    const float w = 1.0f / (l * l);
    // The weights 1 / limit(d)^2 follow the noise (it grows as d^2): the near, precise part of a
    // run counts for what it is worth (single-run scatter about a third lower in the virtual robot
    // than an unweighted fit).
    for (uint8_t k = 0; k < 2; ++k)
      if (fit_[k].on) fit_[k].add(t, cm, w);
  }

  ApproachFit fit_[2] = {ApproachFit{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, false, true}, ApproachFit()};
  uint32_t binUs_ = kDefaultBinUs;
  uint32_t windowUs_ = kDefaultWindowUs;
  float limitBaseCm_ = 2.0f;
  float limitInvGrowth2_ = 1.0f / 900.0f;
  float enterCm_ = 0.0f, leaveCm_ = 0.0f;  // negated when toward_
  uint8_t minPoints_ = kDefaultMinPoints;
  uint8_t stretchState_ = kBefore;
  bool stretchOn_ = false;
  bool toward_ = false;
  // the open bin
  bool binOpen_ = false;
  uint8_t binValid_ = 0;
  uint32_t binStartUs_ = 0;
  uint32_t binSumOffsetUs_ = 0;
  float binSumCm_ = 0.0f;
};

template <typename T>
constexpr uint32_t ApproachSpeedBase<T>::kDefaultBinUs;
template <typename T>
constexpr uint32_t ApproachSpeedBase<T>::kDefaultWindowUs;
template <typename T>
constexpr uint8_t ApproachSpeedBase<T>::kDefaultMinPoints;

}  // namespace detail

/// N: no longer sizes anything (the fit streams and keeps no bins); kept so that ApproachSpeed<N>
/// code compiles unchanged. The window is set by setWindowUs() alone.
template <uint8_t N = 32>
class ApproachSpeed : public detail::ApproachSpeedBase<> {
  static_assert(N >= 3, "ApproachSpeed: a line and its residual need at least 3 bins");
};

}  // namespace encoderless

#endif  // ENCODERLESS_SENSE_APPROACH_SPEED_H
