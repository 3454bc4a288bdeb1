// One linear-speed run of self-calibration step E, as a streaming fit: the weighted least-squares
// slope of IR distance against time over one stretch [nearCm, farCm] of the run, from sums alone
// (about 30 bytes; a buffer of readings would be hundreds).
//
// Readings are admitted by time, not by value: from the first valid one inside the stretch on,
// whatever they read, until the first one past its other end (dropping far readings by value
// would keep those that read short and pull the slope down). A reading's noise in cm grows as d^2
// (the Sharp's noise in volts is even, and dd/dv = d^2/K), so each is weighted by 1/limit(d)^2,
// limit(d) = 2 cm * (1 + (d/30 cm)^2): the near, precise part of a run counts for what it is worth.
// Times and distances enter relative to the first admitted reading, which keeps the sums exact
// enough in float.
#ifndef ENCODERLESS_CALIB_SPEED_RUN_FIT_H
#define ENCODERLESS_CALIB_SPEED_RUN_FIT_H

#include <stdint.h>

#include "../core/numeric.h"
#include "../core/status.h"
#include "../core/timing.h"

namespace encoderless {

class SpeedRunFit {
 public:
  /// Fewest admitted readings for an estimate (~0.8 s of a 38 ms ranger).
  static constexpr uint8_t kMinReadings = 20;

  /// Start a run over [nearCm, farCm], toward the wall (distance falling) or away from it.
  void begin(float nearCm, float farCm, bool toward) {
    *this = SpeedRunFit();
    near_ = nearCm;
    far_ = farCm;
    toward_ = toward;
  }

  /// One reading at tUs (valid = false for what the ranger flagged). Returns true once the run
  /// has left the stretch by its far side (later readings are ignored).
  ENCODERLESS_AVR_NOINLINE bool add(uint32_t tUs, float cm, bool valid) {
    if (state_ == kAfter) return true;
    if (!valid || !isFiniteF(cm)) return false;
    if (state_ == kBefore) {
      if (!(toward_ ? cm < far_ : cm > near_)) return false;
      state_ = kInside;
      t0Us_ = tUs;
      cm0_ = cm;
    }
    if (toward_ ? cm < near_ : cm > far_) {
      state_ = kAfter;
      return true;
    }
    const float x = elapsedS(tUs, t0Us_), y = cm - cm0_;
    const float r = cm * (1.0f / 30.0f);
    const float l = 2.0f * (1.0f + r * r);
    const float w = 1.0f / (l * l);
    const float wx = w * x, wy = w * y;
    sw_ += w;
    swx_ += wx;
    swy_ += wy;
    swxx_ += wx * x;
    swxy_ += wx * y;
    swyy_ += wy * y;
    if (n_ < 0xFFFFu) ++n_;
    return false;
  }

  /// Ok; NotEnoughData (fewer than kMinReadings, or no time spread); Outliers (the readings'
  /// RMS residual is beyond the limit at their distance: something else than a wall at constant
  /// speed was seen).
  Status status() const {
    if (n_ < kMinReadings) return Status::NotEnoughData;
    const float sxx = swxx_ - swx_ * swx_ / sw_;
    if (!(sxx > 0.0f)) return Status::NotEnoughData;
    const float sxy = swxy_ - swx_ * swy_ / sw_;
    const float sse = swyy_ - swy_ * swy_ / sw_ - sxy * sxy / sxx;
    // sse is the sum of (residual / limit)^2: their mean must stay below 1.
    return sse > float(n_) ? Status::Outliers : Status::Ok;
  }

  /// d(distance)/dt, cm/s (negative toward the wall); meaningful when status() is Ok.
  float rateCmPerS() const {
    const float sxx = swxx_ - swx_ * swx_ / sw_;
    return (swxy_ - swx_ * swy_ / sw_) / sxx;
  }
  uint16_t count() const { return n_; }

 private:
  enum : uint8_t { kBefore = 0, kInside = 1, kAfter = 2 };
  uint32_t t0Us_ = 0;
  float cm0_ = 0.0f, near_ = 0.0f, far_ = 0.0f;
  float sw_ = 0.0f, swx_ = 0.0f, swy_ = 0.0f, swxx_ = 0.0f, swxy_ = 0.0f, swyy_ = 0.0f;
  uint16_t n_ = 0;
  uint8_t state_ = kBefore;
  bool toward_ = true;
};

}  // namespace encoderless

#endif  // ENCODERLESS_CALIB_SPEED_RUN_FIT_H
