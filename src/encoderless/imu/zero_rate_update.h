// Zero-velocity update: while the caller says the motors are stopped and the gyro agrees (the rate
// is quiet), the bias estimate follows the measured rate slowly, as the DMP does internally. Works
// on blocks of sensor time; a block is used only if its mean is within kZuptQuietDps of the current
// bias and its sample spread is small, so a robot that is pushed or still coasting does not corrupt
// it. Samples are integer counts summed in a RateBlock; the floats are taken once per block.
#ifndef ENCODERLESS_IMU_ZERO_RATE_UPDATE_H
#define ENCODERLESS_IMU_ZERO_RATE_UPDATE_H

#include <math.h>
#include <stdint.h>

#include "rate_block.h"

namespace encoderless {

/// Zero-velocity update settings (constants: nobody tuned them, and they cost no RAM).
constexpr float kZuptBlockS = 0.5f;     ///< block length, s; also the settle time after the motors stop (coasting)
constexpr float kZuptQuietDps = 0.5f;   ///< |block mean - bias| must be below this, deg/s
constexpr float kZuptMaxStdDps = 0.5f;  ///< block sample standard deviation must be below this, deg/s
constexpr float kZuptTauS = 20.0f;      ///< time constant of the bias update, s (longer = less noise, slower)

class ZeroRateUpdate {
 public:
  /// The caller's word that nothing drives the robot. Setting it (again) restarts the settle time.
  void setStationary(bool s) {
    if (s && !stationary_) resync();
    stationary_ = s;
  }
  bool stationary() const { return stationary_; }
  /// Starts over with the settle time (the shared block was used by something else meanwhile).
  void resync() { phase_ = kStart; }

  /// One rate sample x (counts, bias not removed) summed in b; blockLen: samples in kZuptBlockS.
  /// Returns true when a block just filled: then call endBlock(). Integer work only.
  bool addSample(RateBlock& b, int16_t x, uint16_t blockLen) {
    if (!stationary_) return false;
    if (phase_ != kBlock) {
      if (phase_ == kStart) {
        left_ = blockLen;
        phase_ = kSettling;
      }
      if (left_ > 0) {
        --left_;
        return false;
      }
      phase_ = kBlock;
      b.clear();
      left_ = blockLen;
    }
    if (b.n == 0) b.ref = x;  // deviations from the block's first sample keep the float variance exact
    b.add(x);
    return --left_ == 0;
  }

  /// Judges the block that just filled (dpsPerCount > 0 deg/s per count) against biasDps and starts
  /// the next. Returns the bias correction, deg/s: 0 if the block was not quiet.
  float endBlock(RateBlock& b, float biasDps, float dpsPerCount, uint16_t blockLen) {
    float m, v;
    b.stats(m, v);
    b.clear();
    left_ = blockLen;
    const float meanDps = (m + float(b.ref)) * dpsPerCount - biasDps;
    if (fabsf(meanDps) >= kZuptQuietDps || v * dpsPerCount * dpsPerCount >= kZuptMaxStdDps * kZuptMaxStdDps) {
      if (rejected_ < 0xFFFF) ++rejected_;
      return 0.0f;
    }
    ++updates_;
    return meanDps * (kZuptBlockS / kZuptTauS);
  }

  /// Blocks used / rejected (saturates at 65535) so far.
  uint32_t updates() const { return updates_; }
  uint32_t rejected() const { return rejected_; }

 private:
  enum : uint8_t { kStart, kSettling, kBlock };

  uint32_t updates_ = 0;
  uint16_t rejected_ = 0;
  uint16_t left_ = 0;  // samples left in the settle time or the block
  uint8_t phase_ = kStart;
  bool stationary_ = false;
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_ZERO_RATE_UPDATE_H
