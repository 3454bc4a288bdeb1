// One linear-speed run of self-calibration step E, as a streaming fit: the weighted least-squares
// slope of IR distance against time over one stretch [nearCm, farCm] of the run (about 46 bytes;
// a buffer of readings would be hundreds). Below it, the pieces that turn the runs and the B/C
// staircase into the speed model (the staircase read between its steps, the shape's polyline,
// the track constant pooled over runs).
//
// Readings are admitted by time, not by value: from the first valid one inside the stretch on,
// whatever they read, until the first one past its other end (dropping far readings by value
// would keep those that read short and pull the slope down). A reading's noise in cm grows as d^2
// (the Sharp's noise in volts is even, and dd/dv = d^2/K), so the near, precise part of a run
// should count more: weight 1/limit(d)^2 with limit(d) = 1 + (d/30 cm)^2, which is 3.4 times
// larger at 16 cm than at 35 cm. The weights are whole numbers (3 below 21 cm, 2 below 29 cm,
// else 1; within 15 % of that curve), so the plain LineFit does the work: a reading of weight k
// enters k times, which is exactly the weighted least-squares line.
#ifndef ENCODERLESS_CALIB_SPEED_RUN_FIT_H
#define ENCODERLESS_CALIB_SPEED_RUN_FIT_H

#include <stdint.h>

#include "../core/line_fit.h"
#include "../core/numeric.h"
#include "../core/status.h"
#include "../core/timing.h"
#include "calibration_record.h"

namespace encoderless {

class SpeedRunFit {
 public:
  /// Fewest admitted readings for an estimate (~0.8 s of a 38 ms ranger).
  static constexpr uint8_t kMinReadings = 20;
  /// Largest RMS residual of a run against its line, cm: the ranger's noise is ~2 cm at 40 cm.
  static constexpr float kMaxResidualCm = 4.0f;

  /// Start a run over [nearCm, farCm], toward the wall (distance falling) or away from it.
  void begin(float nearCm, float farCm, bool toward) {
    fit_.reset();
    n_ = 0;
    state_ = kBefore;
    near_ = nearCm;
    far_ = farCm;
    toward_ = toward;
  }

  /// One reading at tUs (valid = false for what the ranger flagged). Returns true once the run
  /// has left the stretch by its far side (later readings are ignored).
  ENCODERLESS_AVR_NOINLINE bool add(uint32_t tUs, float cm, bool valid) {
    if (state_ == kAfter) return true;
    if (!valid || !isFiniteF(cm)) return false;  // a valid distance is positive (10-80 cm)
    if (state_ == kBefore) {
      if (!(toward_ ? detail::lessPositive(cm, far_) : detail::lessPositive(near_, cm))) return false;
      state_ = kInside;
      t0Us_ = tUs;
    }
    if (toward_ ? detail::lessPositive(cm, near_) : detail::lessPositive(far_, cm)) {
      state_ = kAfter;
      return true;
    }
    const float x = elapsedS(tUs, t0Us_);
    const uint8_t k = detail::lessPositive(cm, 21.0f) ? 3 : (detail::lessPositive(cm, 29.0f) ? 2 : 1);
    for (uint8_t i = 0; i < k; ++i) fit_.add(x, cm);
    if (n_ < 0xFF) ++n_;
    return false;
  }

  /// Ok; NotEnoughData (fewer than kMinReadings, or no time spread); Outliers (the readings lie
  /// further from their line than the ranger's noise: something else than a wall at constant
  /// speed was seen).
  Status status() const {
    if (n_ < kMinReadings || !fit_.valid()) return Status::NotEnoughData;
    return fit_.residualRms() > kMaxResidualCm ? Status::Outliers : Status::Ok;
  }

  /// d(distance)/dt, cm/s (negative toward the wall); meaningful when status() is Ok.
  float rateCmPerS() const { return fit_.slope(); }
  /// Readings admitted so far.
  uint8_t count() const { return n_; }

 private:
  enum : uint8_t { kBefore = 0, kInside = 1, kAfter = 2 };
  LineFit fit_;
  uint32_t t0Us_ = 0;
  float near_ = 0.0f, far_ = 0.0f;
  uint8_t n_ = 0, state_ = kBefore;
  bool toward_ = true;
};

// The speed model's shape (see SelfCalibration's sweepShape()): what the B/C staircase says the
// wheels truly give at the speed model's commands, and the runs' pooled scale.

/// Unit of a staircase sample, rad/s (a 16-bit sample then reaches 8 rad/s).
constexpr float kStairUnit = 1.0f / 8192.0f;

/// The settling a staircase step had not finished, from its own samples. A new pulse acts at the
/// servo's next 50 Hz frame, then the wheel lags (first order), so from then on the step's rate
/// lacks D e^{-t/tau} of its final value, whatever the earlier steps left: D depends on where the
/// command fell against the frames (and on a late control step), tau does not. Over three equal
/// windows that follow each other (the step's measuring window in thirds) the lack is D, D rho,
/// D rho^2 (rho = e^{-window/tau}, the same for every step of a servo), so with the windows' mean
/// rates m1, m2, m3 and their mean M the settled rate is
///   M + (m3 - m1) (1 + rho + rho^2) / (3 (1 - rho^2)).
/// rho comes from all steps pooled (the sum of m3 - m2 over the sum of m2 - m1: each step alone is
/// too noisy), the rest from each step's own windows: no step has to share another's phase.
struct StairSettling {
  /// Largest rho believed (tau ~ 9.5 windows, 95 ms for 10 ms windows): a wheel that much slower
  /// than the steps would need longer steps, and the factor grows without bound toward rho = 1.
  static constexpr float kMaxRatio = 0.9f;
  float early = 0.0f, late = 0.0f;  ///< sums of m2 - m1 and m3 - m2 over the steps
  /// One step's window rates (signed so that its speed is positive).
  void add(float m1, float m2, float m3) {
    early += m2 - m1;
    late += m3 - m2;
  }
  /// The factor of m3 - m1 above; 0 when the windows saw no settling (early <= 0: nothing to add).
  float factor() const {
    if (!(early > 0.0f)) return 0.0f;
    const float rho = clamp(late / early, 0.0f, kMaxRatio);
    return (1.0f + rho + rho * rho) / (3.0f * (1.0f - rho * rho));
  }
};

/// A staircase of n >= 2 rate magnitudes r (kStairUnit, one per step, from the first step that
/// moved) at fractional step k: linear between steps, the last one past the end, and below the
/// first toward zero at step k0 (< 0: where the fitted line meets zero). *lackAt gets lack, each
/// step's m3 - m1 (StairSettling, kStairUnit, signed), interpolated alike, in rad/s.
inline float stairRateAt(const uint16_t* r, const int16_t* lack, uint8_t n, float k, float k0, float* lackAt) {
  // In samples' units, scaled once at the end: 16-bit samples and their differences are exact
  // floats, and a power-of-two unit changes no rounding.
  float g, l;
  if (!(k > 0.0f)) {
    const float f = k0 < 0.0f ? maxOf((k - k0) / -k0, 0.0f) : 0.0f;
    g = float(r[0]) * f;
    l = float(lack[0]) * f;
  } else if (!(k < float(n - 1))) {
    g = float(r[n - 1]);
    l = float(lack[n - 1]);
  } else {
    const uint8_t i = uint8_t(k);
    const float f = k - float(i);
    g = float(r[i]) + f * float(int32_t(r[i + 1]) - int32_t(r[i]));
    l = float(lack[i]) + f * float(int32_t(lack[i + 1]) - int32_t(lack[i]));
  }
  *lackAt = l * kStairUnit;
  return g * kStairUnit;
}

/// The shape's value at command x (> 0): the line through the origin and the n >= 1 points p
/// (commands ascending), extended past the last point.
inline float shapeAt(const SpeedPoint* p, uint8_t n, float x) {
  float x0 = 0.0f, y0 = 0.0f;
  uint8_t j = 0;
  for (; j + 1 < n && orderedLess(p[j].commandRadS, x); ++j) {
    x0 = p[j].commandRadS;
    y0 = p[j].speedCmS;
  }
  return y0 + (p[j].speedCmS - y0) * (x - x0) / (p[j].commandRadS - x0);
}

/// One track constant (cm/s of robot speed per rad/s of true wheel rate) from several runs: run
/// i measured v where the shape gives rate g, so it says v / g. A run's slope scatters by a share
/// that grows as the root of its speed (fewer readings, over less time), so each counts as 1 / g.
struct TrackConstant {
  float num = 0.0f, den = 0.0f;
  void add(float speedCmS, float rateRadS) {
    const float w = 1.0f / rateRadS;
    num += speedCmS * w * w;
    den += w;
  }
  /// cm/s per rad/s; NaN before any run.
  float value() const { return num / den; }
};

}  // namespace encoderless

#endif  // ENCODERLESS_CALIB_SPEED_RUN_FIT_H
