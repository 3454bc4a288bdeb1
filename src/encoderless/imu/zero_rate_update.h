// Zero-velocity update: while the caller says the motors are stopped and the gyro agrees (the rate
// is quiet), the bias estimate follows the measured rate slowly, as the DMP does internally. Works
// on blocks of sensor time; a block is used only if its mean is within kZuptQuietDps of the current
// bias and its sample spread is small, so a robot that is pushed or still coasting does not corrupt
// it. The caller sums each block in a RateBlock (integers): the float work is per block.
#ifndef ENCODERLESS_IMU_ZERO_RATE_UPDATE_H
#define ENCODERLESS_IMU_ZERO_RATE_UPDATE_H

#include <math.h>
#include <stdint.h>

#include "../core/numeric.h"

namespace encoderless {

/// Zero-velocity update settings (constants: nobody tuned them, and they cost no RAM).
constexpr float kZuptBlockS = 0.5f;     ///< block length, s; one block is the settle time after the motors stop (coasting)
constexpr float kZuptQuietDps = 0.5f;   ///< |block mean - bias| must be below this, deg/s
constexpr float kZuptMaxStdDps = 0.5f;  ///< block sample standard deviation must be below this, deg/s
constexpr float kZuptTauS = 20.0f;      ///< time constant of the bias update, s (longer = less noise, slower)

class ZeroRateUpdate {
 public:
  /// The caller's word that nothing drives the robot. Setting it (again) restarts the settle time.
  ENCODERLESS_ALWAYS_INLINE void setStationary(bool s) {
    if (s && !stationary_) resync();
    stationary_ = s;
  }
  ENCODERLESS_ALWAYS_INLINE bool stationary() const { return stationary_; }
  /// Starts over with the settle time: the next block is not used.
  ENCODERLESS_ALWAYS_INLINE void resync() { settled_ = false; }

  /// One block of kZuptBlockS while stationary (the caller sums it): its mean rate (deg/s, bias not
  /// removed) and sample variance ((deg/s)^2). The first block after resync() is the settle time
  /// (coasting) and is dropped. Returns true if biasDps (deg/s) was moved toward a quiet block.
  ENCODERLESS_ALWAYS_INLINE bool addBlock(float meanDps, float varDps, float& biasDps) {
    if (!settled_) {
      settled_ = true;
      return false;
    }
    const float d = meanDps - biasDps;
    if (fabsf(d) >= kZuptQuietDps || varDps >= kZuptMaxStdDps * kZuptMaxStdDps) {
      ++rejected_;
      return false;
    }
    ++updates_;
    biasDps += d * (kZuptBlockS / kZuptTauS);
    return true;
  }

  /// Blocks used / rejected (modulo 65536) so far.
  uint32_t updates() const { return updates_; }
  uint32_t rejected() const { return rejected_; }

 private:
  uint32_t updates_ = 0;
  uint16_t rejected_ = 0;
  bool settled_ = false;
  bool stationary_ = false;
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_ZERO_RATE_UPDATE_H
