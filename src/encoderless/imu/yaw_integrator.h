// Continuous yaw from a stream of rotation increments: bias and scale correction, a fine/whole
// split of the accumulator so that tiny increments are not lost in float once the robot has turned
// many times, the rate of the last batch, and gap filling (time lost to a FIFO reset) with that rate.
#ifndef ENCODERLESS_IMU_YAW_INTEGRATOR_H
#define ENCODERLESS_IMU_YAW_INTEGRATOR_H

#include <math.h>
#include <stdint.h>

namespace encoderless {

class YawIntegrator {
 public:
  /// Sets the yaw (deg, any value) and forgets the rate. Blocks on nothing.
  void reset(float yawDeg = 0.0f) {
    whole_ = int32_t(yawDeg);
    frac_ = yawDeg - float(whole_);
    rateDps_ = 0.0f;
    batchDeg_ = 0.0f;
    batchS_ = 0.0f;
  }

  /// Sets the yaw (deg) and keeps the rate, bias and scale.
  void setYawDeg(float yawDeg) {
    whole_ = int32_t(yawDeg);
    frac_ = yawDeg - float(whole_);
  }

  /// One measured rotation increment (deg, as the sensor saw it, bias not removed) over dtS
  /// seconds of sensor time. yaw += (deltaDeg - bias * dtS) * scale.
  void addDelta(float deltaDeg, float dtS) {
    const float d = (deltaDeg - biasDps_ * dtS) * scale_;
    accumulate(d);
    batchDeg_ += d;
    batchS_ += dtS;
  }
  /// One rate sample (deg/s, bias not removed) held for dtS seconds.
  void addRate(float rateDps, float dtS) { addDelta(rateDps * dtS, dtS); }

  /// Ends a batch of samples: rateDps() becomes the corrected mean rate over the batch.
  void endBatch() {
    if (batchS_ > 0.0f) rateDps_ = batchDeg_ / batchS_;
    batchDeg_ = 0.0f;
    batchS_ = 0.0f;
  }

  /// Integrates dtS seconds for which no samples exist with the last corrected rate.
  void fillGap(float dtS) {
    if (dtS > 0.0f) accumulate(rateDps_ * dtS);
  }

  /// Adds a correction in degrees (e.g. after a bias estimate improved for a window already integrated).
  void adjust(float deg) { accumulate(deg); }

  /// Continuous yaw, degrees, CCW positive.
  float yawDeg() const { return float(whole_) + frac_; }
  /// Corrected yaw rate of the last batch, deg/s.
  float rateDps() const { return rateDps_; }

  void setBiasDps(float b) { biasDps_ = b; }
  float biasDps() const { return biasDps_; }
  /// Multiplies every corrected increment (1 = none; 1/1.02 for a gyro that reads 2 % high;
  /// negative for a chip mounted upside down).
  void setScale(float s) { scale_ = s; }
  float scale() const { return scale_; }

 private:
  void accumulate(float d) {
    frac_ += d;
    if (frac_ >= 1.0f || frac_ <= -1.0f) {
      const int32_t w = int32_t(frac_);  // toward zero: |frac_| stays below 1
      whole_ += w;
      frac_ -= float(w);
    }
  }

  int32_t whole_ = 0;
  float frac_ = 0.0f;
  float biasDps_ = 0.0f;
  float scale_ = 1.0f;
  float rateDps_ = 0.0f;
  float batchDeg_ = 0.0f;
  float batchS_ = 0.0f;
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_YAW_INTEGRATOR_H
