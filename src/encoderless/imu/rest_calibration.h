// Gyro bias at rest as a non-blocking procedure: the mean of the rate over a window of sensor time,
// accepted only if the window looks still. "Still" is judged three ways, because a gyro cannot see a
// perfectly constant rotation: the sample spread (bumps, vibration), the spread of the means of
// eight equal segments of the window (slow pushes), and a plausible magnitude (the MPU6050's
// zero-rate offset is within +-20 deg/s). A window that fails any of them starts again; after the
// timeout the procedure gives up with Moved (it kept seeing motion) or Timeout (no or unsettled data).
// Samples are integer counts (gyro LSB; milli-deg/s in DMP mode) summed in a RateBlock; the float
// statistics are taken once per segment, not once per sample.
#ifndef ENCODERLESS_IMU_REST_CALIBRATION_H
#define ENCODERLESS_IMU_REST_CALIBRATION_H

#include <math.h>
#include <stdint.h>

#include "../core/status.h"
#include "../core/timing.h"
#include "rate_block.h"

namespace encoderless {

struct RestCalibrationConfig {
  float windowS = 8.0f;   ///< sensor time averaged, s (bias error ~ noise / sqrt(window))
  float timeoutS = 30.0f;  ///< give up after this much host time, s (< 35 min)
};

/// Stillness limits (nobody tuned them; constants cost no RAM and no start-up code).
constexpr float kRestMaxStdDps = 0.5f;            ///< sample standard deviation above this = moved
constexpr float kRestMaxSegmentSpreadDps = 0.1f;  ///< max - min of the eight segment means above this = moved
constexpr float kRestMaxAbsRateDps = 25.0f;       ///< a mean beyond this is no zero-rate offset = moved
/// DMP mode: the DMP removes the bias itself; a window counts only once |mean| is below this
/// (its start-up transient has ended), 0.5 deg/min.
constexpr float kRestSettledDps = 0.5f / 60.0f;

class RestCalibration {
 public:
  static const uint8_t kSegments = 8;

  /// Settings used by start().
  RestCalibrationConfig& config() { return cfg_; }

  /// Starts (or restarts) the procedure at host time nowUs. periodS: sensor time per sample;
  /// dpsPerCount (> 0): deg/s per count given to addSample(); settled: accept only a window whose
  /// mean is within kRestSettledDps (DMP mode); minTimeoutS: lower bound of config().timeoutS for
  /// this run. The caller clears the block it will pass to addSample(). Blocks on nothing.
  void start(uint32_t nowUs, float periodS, float dpsPerCount, bool settled = false, float minTimeoutS = 0.0f) {
    deadlineUs_ = nowUs + secondsToUs(cfg_.timeoutS > minTimeoutS ? cfg_.timeoutS : minTimeoutS);
    const int32_t len = int32_t(cfg_.windowS * (1.0f / float(kSegments)) / periodS + 0.5f);
    segLen_ = len < 1 ? 1 : len > 60000 ? 60000 : uint16_t(len);
    k_ = dpsPerCount;
    settled_ = settled;
    status_ = Status::Busy;
    restarts_ = 0;
    sawMotion_ = false;
    segs_ = 0;
  }
  /// Stops a running procedure; status becomes Aborted.
  void abort() {
    if (status_ == Status::Busy) status_ = Status::Aborted;
  }

  /// One rate sample (counts, bias not removed), summed in b (shared with the zero-velocity update,
  /// which does not run meanwhile).
  void addSample(RateBlock& b, int16_t x) {
    if (status_ != Status::Busy) return;
    if (segs_ == 0 && b.n == 0) b.ref = ref_ = x;  // a new window: deviations from its first sample
    b.add(x);
    if (b.n >= segLen_) endSegment(b);
  }

  /// Checks the timeout (host time). Returns Busy, Ok, Moved, Timeout or Aborted; NotStarted before start().
  Status poll(uint32_t nowUs) {
    if (status_ == Status::Busy && reached(nowUs, deadlineUs_)) status_ = sawMotion_ ? Status::Moved : Status::Timeout;
    return status_;
  }
  Status status() const { return status_; }
  bool running() const { return status_ == Status::Busy; }

  /// Mean rate of the accepted window, deg/s (valid once status() is Ok).
  float biasDps() const { return (sumM_ * (1.0f / float(kSegments)) + float(ref_)) * k_; }
  /// Samples in the accepted window (its sensor time is this times the period).
  uint32_t windowSamples() const { return uint32_t(segLen_) * kSegments; }
  /// 1-sigma uncertainty of biasDps() as a drift, deg/min: the larger of the sample and the
  /// segment-mean estimates (the latter also sees slow wander and correlated noise). 0 unless Ok.
  float residualDriftDpm() const {
    if (status_ != Status::Ok) return 0.0f;
    const float n = float(kSegments);
    const float segVar = (sumM2_ - sumM_ * sumM_ * (1.0f / n)) * (1.0f / (n - 1.0f));  // of the segment means
    const float a = sumV_ * (1.0f / n) / float(windowSamples()), b = segVar * (1.0f / n);
    return 60.0f * sqrtf(a > b ? a : b) * k_;
  }
  /// Windows thrown away so far.
  uint16_t restarts() const { return restarts_; }

 private:
  void endSegment(RateBlock& b) {
    float m, v;
    b.stats(m, v);
    b.clear();
    if (segs_ == 0) {
      sumM_ = sumM2_ = sumV_ = 0.0f;
      segMin_ = segMax_ = m;
    }
    if (m < segMin_) segMin_ = m;
    if (m > segMax_) segMax_ = m;
    sumM_ += m;
    sumM2_ += m * m;
    sumV_ += v;
    ++segs_;
    // Judged per segment: the sample spread inside it, the spread of the means so far, its mean.
    if (v * k_ * k_ > kRestMaxStdDps * kRestMaxStdDps || (segMax_ - segMin_) * k_ > kRestMaxSegmentSpreadDps ||
        fabsf((m + float(ref_)) * k_) > kRestMaxAbsRateDps) {
      restart(true);
      return;
    }
    if (segs_ < kSegments) return;
    if (settled_ && fabsf(biasDps()) > kRestSettledDps) {
      restart(false);
      return;
    }
    status_ = Status::Ok;
  }
  void restart(bool motion) {
    if (restarts_ < 0xFFFF) ++restarts_;
    if (motion) sawMotion_ = true;
    segs_ = 0;
  }

  RestCalibrationConfig cfg_;
  float k_ = 1.0f;  // deg/s per count
  // Sums over the segments of their mean (counts - ref), its square and their variance; extremes of the means.
  float sumM_ = 0.0f, sumM2_ = 0.0f, sumV_ = 0.0f, segMin_ = 0.0f, segMax_ = 0.0f;
  uint32_t deadlineUs_ = 0;
  uint16_t segLen_ = 1;
  uint16_t restarts_ = 0;
  int16_t ref_ = 0;
  uint8_t segs_ = 0;
  Status status_ = Status::NotStarted;
  bool sawMotion_ = false, settled_ = false;
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_REST_CALIBRATION_H
