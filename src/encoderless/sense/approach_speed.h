// Speed toward (or away from) a wall from distance readings: the least-squares slope of distance
// against time over a sliding window, with its residual, rejected with a reason when the window
// has too few valid points or outliers. How the thesis measured real linear speed (step E).
//
// Readings are first averaged into bins (100 ms by default: ~2.6 sensor measurements each), so a
// reader updating every 10 ms costs no more memory than one updating every 40 ms; the window
// holds up to N bins. Times enter the fit as seconds since the window's first bin (wrap-safe and
// exact in float), never as raw microsecond stamps (a float has 24 bits: 16 s in µs).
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

#include "../core/line_fit.h"
#include "../core/numeric.h"
#include "../core/ring_buffer.h"
#include "../core/status.h"
#include "../core/timing.h"
#include "fold_back_guard.h"

namespace encoderless {

/// N: bins kept (8 bytes each). Window = the bins no older than windowUs, at most N.
template <uint8_t N = 32>
class ApproachSpeed {
  static_assert(N >= 3, "ApproachSpeed: a line and its residual need at least 3 bins");

 public:
  static constexpr uint32_t kDefaultBinUs = 100000;
  static constexpr uint32_t kDefaultWindowUs = 3000000;
  static constexpr uint8_t kDefaultMinPoints = 8;

  /// Bin length, µs (> 0; up to 10 s). Takes effect at the next bin.
  void setBinUs(uint32_t binUs) { binUs_ = binUs > 0 ? binUs : 1; }
  /// Window length, µs: older bins are left out of the fit.
  void setWindowUs(uint32_t windowUs) { windowUs_ = windowUs; }
  /// Fewest valid bins (>= 3) in the window for an estimate; fewer gives NotEnoughData.
  void setMinPoints(uint8_t n) { minPoints_ = n < 3 ? 3 : n; }
  /// Largest allowed |residual| of one bin at distance d: baseCm * (1 + (d / growthCm)^2); one bin
  /// beyond it rejects the window as Outliers. The Sharp's noise in cm grows as d^2 (its noise in
  /// volts is even, and dd/dv = d^2/K), so the limit does too. Defaults 2 cm and 30 cm (2.2 cm at
  /// 10 cm, 4 cm at 30, 5.6 at 40): 4-5 sigma of a 100 ms bin of GNBot-like readings (0.025 V) at
  /// 30-40 cm, and a floor nearer, where the noise is far smaller than anything else in the beam.
  void setResidualLimit(float baseCm, float growthCm = 30.0f) {
    limitBaseCm_ = baseCm;
    limitGrowthCm_ = growthCm > 0.0f ? growthCm : 1.0f;
  }
  /// The limit at a distance, cm (see setResidualLimit).
  float residualLimitCm(float distanceCm) const {
    const float r = distanceCm / limitGrowthCm_;
    return limitBaseCm_ * (1.0f + r * r);
  }

  /// Use only one stretch of the run, [nearCm, farCm]. motion Toward: readings count from the first
  /// valid one below farCm until the first valid one below nearCm (excluded, as is all after it);
  /// Away: from the first valid one above nearCm until the first above farCm. StillOrUnknown (the
  /// default): no stretch, every valid reading counts. Applies from the next add(); reset() rearms.
  void setStretch(float nearCm, float farCm, WallMotion motion) {
    stretchNearCm_ = nearCm;
    stretchFarCm_ = farCm;
    stretchMotion_ = motion;
    stretchState_ = kBefore;
  }
  /// True while readings are being admitted (always true without a stretch).
  bool inStretch() const { return stretchMotion_ == WallMotion::StillOrUnknown || stretchState_ == kInside; }
  /// True once the run has left the stretch by its other end: no more readings count, and the
  /// estimate stays that of the stretch (its last windowUs: make the window hold the whole stretch).
  bool stretchDone() const { return stretchMotion_ != WallMotion::StillOrUnknown && stretchState_ == kAfter; }

  /// Forget all readings (e.g. when a new run starts).
  void reset() {
    stretchState_ = kBefore;
    bins_.clear();
    binOpen_ = false;
    status_ = Status::NotEnoughData;
    rate_ = rms_ = worst_ = stdErr_ = NAN;
    validInWindow_ = 0;
    spanS_ = 0.0f;
  }

  /// Feed one reading taken at tUs; valid = false for readings a sensor flagged (they still count
  /// as time passing). Returns true when a bin was closed and the estimate recomputed (O(N) floats).
  /// After a stretch is done (see setStretch) it ignores readings and keeps that estimate.
  bool add(uint32_t tUs, float distanceCm, bool valid) {
    if (stretchDone()) return false;  // the stretch's estimate stays as it is
    valid = valid && isFiniteF(distanceCm) && admit(distanceCm);
    if (stretchDone()) {  // this reading left the stretch: close the last bin, then freeze
      if (!binOpen_) return false;
      closeBin();
      evaluate();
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
    if (valid && isFiniteF(distanceCm) && binValid_ < 0xFFu) {
      ++binValid_;
      binSumCm_ += distanceCm;
      binSumOffsetUs_ += elapsedUs(tUs, binStartUs_);
    }
    if (closed) evaluate();
    return closed;
  }

  /// Ok, NotEnoughData (fewer than minPoints valid bins in the window) or Outliers (a residual
  /// beyond the limit: something else than a wall at constant speed was seen).
  Status status() const { return status_; }
  /// d(distance)/dt, cm/s: negative while approaching. NaN unless status() is Ok.
  float rangeRateCmPerS() const { return status_ == Status::Ok ? rate_ : NAN; }
  /// Speed toward the wall, cm/s (= -rangeRateCmPerS()): negative while moving away. NaN unless Ok.
  float approachSpeedCmPerS() const { return status_ == Status::Ok ? -rate_ : NAN; }
  /// RMS and largest absolute residual of the last fit, cm, and the slope's standard error, cm/s
  /// (NaN before the first fit; set also when the window was rejected as Outliers, to show why).
  float residualRmsCm() const { return rms_; }
  float worstResidualCm() const { return worst_; }
  float slopeStdErrCmPerS() const { return stdErr_; }
  /// Valid bins in the last window and their time span, s.
  uint8_t validPoints() const { return validInWindow_; }
  float spanS() const { return spanS_; }

 private:
  struct Bin {
    uint32_t tUs;  // mean time of its valid readings
    float cm;      // mean distance; NaN when it had no valid reading
  };

  enum : uint8_t { kBefore = 0, kInside = 1, kAfter = 2 };

  /// The stretch gate for one valid reading: true if it counts.
  bool admit(float cm) {
    if (stretchMotion_ == WallMotion::StillOrUnknown) return true;
    const bool toward = stretchMotion_ == WallMotion::Toward;
    if (stretchState_ == kBefore && (toward ? cm < stretchFarCm_ : cm > stretchNearCm_))
      stretchState_ = kInside;
    if (stretchState_ == kInside && (toward ? cm < stretchNearCm_ : cm > stretchFarCm_))
      stretchState_ = kAfter;
    return stretchState_ == kInside;
  }

  void closeBin() {
    Bin b;
    if (binValid_ > 0) {
      b.tUs = binStartUs_ + binSumOffsetUs_ / binValid_;
      b.cm = binSumCm_ / float(binValid_);
    } else {
      b.tUs = binStartUs_;
      b.cm = NAN;
    }
    bins_.push(b);
    binOpen_ = false;
  }

  void evaluate() {
    const uint8_t n = bins_.size();
    const uint32_t newestUs = bins_.newest().tUs;
    // First bin inside the window (bins are in time order).
    uint8_t first = 0;
    while (first < n && elapsedUs(newestUs, bins_[first].tUs) > windowUs_) ++first;
    uint8_t firstValid = first;
    while (firstValid < n && !isFiniteF(bins_[firstValid].cm)) ++firstValid;
    LineFit line;
    float sumX = 0.0f, lastX = 0.0f;
    for (uint8_t i = firstValid; i < n; ++i) {
      if (!isFiniteF(bins_[i].cm)) continue;
      lastX = elapsedS(bins_[i].tUs, bins_[firstValid].tUs);
      line.add(lastX, bins_[i].cm);
      sumX += lastX;
    }
    validInWindow_ = uint8_t(line.count());
    spanS_ = lastX;
    if (validInWindow_ < minPoints_ || !line.valid()) {
      status_ = Status::NotEnoughData;
      rate_ = rms_ = worst_ = stdErr_ = NAN;
      return;
    }
    const float meanX = sumX / float(validInWindow_);
    float worst = 0.0f, sxx = 0.0f;
    bool outlier = false;
    for (uint8_t i = firstValid; i < n; ++i) {
      if (!isFiniteF(bins_[i].cm)) continue;
      const float x = elapsedS(bins_[i].tUs, bins_[firstValid].tUs);
      const float fitted = line.predict(x);
      const float res = absOf(bins_[i].cm - fitted);
      worst = maxOf(worst, res);
      outlier = outlier || res > residualLimitCm(fitted);
      sxx += (x - meanX) * (x - meanX);
    }
    // The slope itself from a weighted fit: a bin's noise grows as d^2 (see setResidualLimit), so
    // weights 1 / limit(d)^2 let the near, precise part of a run count for what it is worth
    // (single-run scatter about a third lower in the virtual robot than the plain fit).
    float sw = 0.0f, swx = 0.0f, swy = 0.0f, swxx = 0.0f, swxy = 0.0f;
    for (uint8_t i = firstValid; i < n; ++i) {
      if (!isFiniteF(bins_[i].cm)) continue;
      const float x = elapsedS(bins_[i].tUs, bins_[firstValid].tUs) - meanX;
      const float l = residualLimitCm(bins_[i].cm);
      const float w = 1.0f / (l * l);
      sw += w;
      swx += w * x;
      swy += w * bins_[i].cm;
      swxx += w * x * x;
      swxy += w * x * bins_[i].cm;
    }
    const float den = sw * swxx - swx * swx;
    rate_ = den > 0.0f ? (sw * swxy - swx * swy) / den : line.slope();
    rms_ = line.residualRms();
    worst_ = worst;
    const float dof = float(validInWindow_ - 2);
    stdErr_ = sxx > 0.0f ? sqrtf(rms_ * rms_ * float(validInWindow_) / dof / sxx) : NAN;
    status_ = outlier ? Status::Outliers : Status::Ok;
  }

  RingBuffer<Bin, N> bins_;
  uint32_t binUs_ = kDefaultBinUs;
  uint32_t windowUs_ = kDefaultWindowUs;
  float limitBaseCm_ = 2.0f;
  float limitGrowthCm_ = 30.0f;
  uint8_t minPoints_ = kDefaultMinPoints;
  float stretchNearCm_ = 0.0f, stretchFarCm_ = 0.0f;
  WallMotion stretchMotion_ = WallMotion::StillOrUnknown;
  uint8_t stretchState_ = kBefore;
  // the open bin
  bool binOpen_ = false;
  uint32_t binStartUs_ = 0;
  uint32_t binSumOffsetUs_ = 0;
  float binSumCm_ = 0.0f;
  uint8_t binValid_ = 0;
  // the last estimate
  Status status_ = Status::NotEnoughData;
  float rate_ = NAN, rms_ = NAN, worst_ = NAN, stdErr_ = NAN;
  float spanS_ = 0.0f;
  uint8_t validInWindow_ = 0;
};

template <uint8_t N>
constexpr uint32_t ApproachSpeed<N>::kDefaultBinUs;
template <uint8_t N>
constexpr uint32_t ApproachSpeed<N>::kDefaultWindowUs;
template <uint8_t N>
constexpr uint8_t ApproachSpeed<N>::kDefaultMinPoints;

}  // namespace encoderless

#endif  // ENCODERLESS_SENSE_APPROACH_SPEED_H
