// Zero-velocity update: while the caller says the motors are stopped and the gyro agrees (the rate
// is quiet), the bias estimate follows the measured rate slowly, as the DMP does internally. Works
// on blocks of sensor time; a block is used only if its mean is within quietDps of the current bias
// and its sample spread is small, so a robot that is pushed or still coasting does not corrupt it.
#ifndef ENCODERLESS_IMU_ZERO_RATE_UPDATE_H
#define ENCODERLESS_IMU_ZERO_RATE_UPDATE_H

#include <math.h>
#include <stdint.h>

namespace encoderless {

struct ZeroRateUpdateConfig {
  float settleS = 0.5f;    ///< sensor time ignored after the motors stop (coasting), s
  float blockS = 0.5f;     ///< block length, s
  float quietDps = 0.5f;   ///< |block mean - bias| must be below this, deg/s
  float maxStdDps = 0.5f;  ///< block sample standard deviation must be below this, deg/s
  float tauS = 20.0f;      ///< time constant of the bias update, s (longer = less noise, slower)
};

class ZeroRateUpdate {
 public:
  void setConfig(const ZeroRateUpdateConfig& c) { cfg_ = c; }
  const ZeroRateUpdateConfig& config() const { return cfg_; }

  /// The caller's word that nothing drives the robot. Setting it (again) restarts the settle time.
  void setStationary(bool s) {
    if (s && !stationary_) {
      settledS_ = 0.0f;
      clearBlock();
    }
    stationary_ = s;
  }
  bool stationary() const { return stationary_; }

  /// One rate sample (deg/s, bias not removed) over dtS s. Returns true when a quiet block just
  /// ended and bias (deg/s) was moved toward it.
  bool addSample(float rateDps, float dtS, float& biasDps) {
    if (!stationary_) return false;
    if (settledS_ < cfg_.settleS) {
      settledS_ += dtS;
      return false;
    }
    const float d = rateDps - biasDps;
    sum_ += d;
    sumSq_ += d * d;
    ++n_;
    blockS_ += dtS;
    if (blockS_ < cfg_.blockS) return false;
    const float mean = sum_ / float(n_);
    float var = sumSq_ / float(n_) - mean * mean;
    if (var < 0.0f) var = 0.0f;
    const float used = blockS_;
    clearBlock();
    if (fabsf(mean) >= cfg_.quietDps || sqrtf(var) >= cfg_.maxStdDps) {
      ++rejected_;
      return false;
    }
    float k = used / cfg_.tauS;
    if (k > 1.0f) k = 1.0f;
    biasDps += mean * k;
    ++updates_;
    return true;
  }

  /// Blocks used / rejected so far.
  uint32_t updates() const { return updates_; }
  uint32_t rejected() const { return rejected_; }

 private:
  void clearBlock() {
    sum_ = 0.0f;
    sumSq_ = 0.0f;
    n_ = 0;
    blockS_ = 0.0f;
  }

  ZeroRateUpdateConfig cfg_;
  bool stationary_ = false;
  float settledS_ = 0.0f;
  float sum_ = 0.0f, sumSq_ = 0.0f, blockS_ = 0.0f;
  uint16_t n_ = 0;
  uint32_t updates_ = 0, rejected_ = 0;
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_ZERO_RATE_UPDATE_H
