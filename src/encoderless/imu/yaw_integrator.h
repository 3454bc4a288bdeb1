// Continuous yaw from a stream of rotation increments: bias and scale correction, a fine/whole
// split of the accumulator so that tiny increments are not lost in float once the robot has turned
// many times, the rate of the last increment, and gap filling (time lost to a FIFO reset) with it.
// The driver feeds one increment per FIFO read (the sum of its samples), not one per sample: the
// float work is per update, not per 5 ms sample; a read of one sample takes two float operations.
#ifndef ENCODERLESS_IMU_YAW_INTEGRATOR_H
#define ENCODERLESS_IMU_YAW_INTEGRATOR_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "../core/numeric.h"

namespace encoderless {

class YawIntegrator {
 public:
  /// Sets the yaw (deg, any value) and forgets the rate. Blocks on nothing.
  void reset(float yawDeg) {
    setYawDeg(yawDeg);
    lastDeg_ = 0.0f;
    lastS_ = 0.0f;
  }
  /// Yaw 0 and no rate (one memset of the first four members: 0.0f is all zero bits).
  ENCODERLESS_ALWAYS_INLINE void reset() { memset(this, 0, offsetof(YawIntegrator, biasDps_)); }

  /// Sets the yaw (deg) and keeps the rate, bias and scale.
  void setYawDeg(float yawDeg) {
    whole_ = int32_t(yawDeg);
    frac_ = yawDeg - float(whole_);
  }

  /// One measured rotation increment (deg, as the sensor saw it, bias not removed) over dtS > 0
  /// seconds of sensor time: yaw += (deltaDeg - bias * dtS) * scale; rateDps() becomes its rate.
  ENCODERLESS_ALWAYS_INLINE void addDelta(float deltaDeg, float dtS) {
    const float d = (deltaDeg - biasDps_ * dtS) * scale_;
    accumulate(d);
    lastDeg_ = d;
    lastS_ = dtS;
  }
  /// The unit of addSample(): degrees per count of one sample (the gyro's deg/s per count times
  /// its period) and that period, s.
  void setSampleUnit(float degPerCount, float periodS) {
    unit_ = degPerCount;
    periodS_ = periodS;
    refresh();
  }
  /// One gyro sample in counts: addDelta(counts * unit, period), with the bias and the scale folded
  /// into two constants (one multiply and one subtraction where addDelta takes four products).
  ENCODERLESS_ALWAYS_INLINE void addSample(int32_t counts) {
    const float d = float(counts) * countDeg_ - biasStepDeg_;
    accumulate(d);
    lastDeg_ = d;
    lastS_ = periodS_;
  }

  /// One rate sample (deg/s, bias not removed) held for dtS seconds.
  void addRate(float rateDps, float dtS) { addDelta(rateDps * dtS, dtS); }

  /// Integrates dtS seconds for which no samples exist with the last corrected rate.
  ENCODERLESS_ALWAYS_INLINE void fillGap(float dtS) {
    if (floatBits(dtS) > 0) accumulate(rateDps() * dtS);
  }

  /// Adds a correction in degrees (e.g. after a bias estimate improved for a window already integrated).
  ENCODERLESS_ALWAYS_INLINE void adjust(float deg) { accumulate(deg); }

  /// Continuous yaw, degrees, CCW positive.
  ENCODERLESS_ALWAYS_INLINE float yawDeg() const { return float(whole_) + frac_; }
  /// Corrected yaw rate of the last increment, deg/s (0 before one). Divides only when asked.
  ENCODERLESS_AVR_NOINLINE float rateDps() const { return floatBits(lastS_) > 0 ? lastDeg_ / lastS_ : 0.0f; }

  ENCODERLESS_ALWAYS_INLINE void setBiasDps(float b) {
    biasDps_ = b;
    refresh();
  }
  ENCODERLESS_ALWAYS_INLINE float biasDps() const { return biasDps_; }
  /// Multiplies every corrected increment (1 = none; 1/1.02 for a gyro that reads 2 % high;
  /// negative for a chip mounted upside down).
  ENCODERLESS_ALWAYS_INLINE void setScale(float s) {
    scale_ = s;
    refresh();
  }
  ENCODERLESS_ALWAYS_INLINE float scale() const { return scale_; }

 private:
  void accumulate(float d) {
    frac_ += d;
    if (magnitudeBits(frac_) >= 0x3F800000UL) {  // |frac_| >= 1 without two float compares
      const int32_t w = int32_t(frac_);           // toward zero: |frac_| stays below 1
      whole_ += w;
      frac_ -= float(w);
    }
  }

  // addSample()'s constants from the unit, period, bias and scale.
  ENCODERLESS_AVR_NOINLINE void refresh() {
    countDeg_ = unit_ * scale_;
    biasStepDeg_ = biasDps_ * periodS_ * scale_;
  }

  // reset() clears the members before biasDps_.
  int32_t whole_ = 0;
  float frac_ = 0.0f;
  float lastDeg_ = 0.0f;
  float lastS_ = 0.0f;
  float biasDps_ = 0.0f;
  float scale_ = 1.0f;
  float unit_ = 0.0f, periodS_ = 0.0f;            // of one sample: deg per count, s
  float countDeg_ = 0.0f, biasStepDeg_ = 0.0f;  // corrected deg per count, bias per sample (deg)
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_YAW_INTEGRATOR_H
