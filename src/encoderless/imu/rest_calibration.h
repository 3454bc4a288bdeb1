// Gyro bias at rest as a non-blocking procedure: the mean of the rate over a window of sensor time,
// accepted only if the window looks still. "Still" is judged three ways, because a gyro cannot see a
// perfectly constant rotation: the sample spread (bumps, vibration), the spread of the means of
// eight equal segments of the window (slow pushes), and a plausible magnitude (the MPU6050's
// zero-rate offset is within +-20 deg/s). A window that fails any of them starts again; after the
// timeout the procedure gives up with Moved (it kept seeing motion) or Timeout (no or unsettled data).
// The caller sums the samples of each segment in a RateBlock (integers) and hands over its mean and
// variance: the float work is per segment, not per sample. The procedure keeps the eight means and
// judges them with integer compares of their bits; their sum and spread are taken only when asked.
#ifndef ENCODERLESS_IMU_REST_CALIBRATION_H
#define ENCODERLESS_IMU_REST_CALIBRATION_H

#include <math.h>
#include <stdint.h>

#include "../core/status.h"
#include "../core/timing.h"
#include "../core/numeric.h"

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
  ENCODERLESS_ALWAYS_INLINE RestCalibrationConfig& config() { return cfg_; }

  /// Starts (or restarts) the procedure at host time nowUs. periodS: sensor time per sample (the
  /// segment length in samples follows from it); settled: requireSettled() too. Blocks on nothing.
  ENCODERLESS_ALWAYS_INLINE void start(uint32_t nowUs, float periodS, bool settled = false) {
    deadlineUs_ = nowUs + secondsToUs(cfg_.timeoutS);
    const int32_t len = int32_t(cfg_.windowS * (1.0f / float(kSegments)) / periodS + 0.5f);
    segLen_ = len < 1 ? 1 : len > 30000 ? 30000 : uint16_t(len);
    settled_ = false;
    if (settled) requireSettled();
    status_ = Status::Busy;
    restarts_ = 0;
    sawMotion_ = false;
    segs_ = 0;
  }
  /// DMP mode, right after start(): accept only a window whose mean is within kRestSettledDps
  /// (checkSettled() after each segment), and wait at least 60 s before timing out. Apart from
  /// start() so that raw-gyro sketches do not link it.
  void requireSettled() {
    settled_ = true;
    if (cfg_.timeoutS < 60.0f) deadlineUs_ += 60000000u - secondsToUs(cfg_.timeoutS);  // start + 60 s
  }
  /// After each addSegment() when settled is required: an accepted window whose mean is not within
  /// kRestSettledDps is thrown away (status back to Busy).
  void checkSettled() {
    if (!settled_ || status_ != Status::Ok || magnitudeBits(biasDps()) <= bitsOf(kRestSettledDps)) return;
    status_ = Status::Busy;
    restart(false);
  }
  /// Stops a running procedure; status becomes Aborted.
  void abort() {
    if (status_ == Status::Busy) status_ = Status::Aborted;
  }
  /// Samples per segment (the caller sums them in a RateBlock and hands over each full one).
  ENCODERLESS_ALWAYS_INLINE uint16_t segmentSamples() const { return segLen_; }

  /// One full segment: its mean rate (deg/s, bias not removed) and sample variance ((deg/s)^2).
  ENCODERLESS_ALWAYS_INLINE void addSegment(float meanDps, float varDps) {
    if (status_ != Status::Busy) return;
    if (segs_ == 0) {
      sumV_ = 0.0f;
      lo_ = hi_ = meanDps;
    }
    means_[segs_++] = meanDps;
    sumV_ += varDps;
    if (meanDps < lo_) lo_ = meanDps;
    if (meanDps > hi_) hi_ = meanDps;
    // Judged per segment: the sample spread inside it, the spread of the means so far, its mean
    // (hi_ - lo_ >= 0 and the limits are positive: the bits order them).
    if (floatBits(varDps) > floatBits(kRestMaxStdDps * kRestMaxStdDps) ||
        floatBits(hi_ - lo_) > floatBits(kRestMaxSegmentSpreadDps) ||
        magnitudeBits(meanDps) > bitsOf(kRestMaxAbsRateDps)) {
      restart(true);
      return;
    }
    if (segs_ == kSegments) status_ = Status::Ok;
  }

  /// Checks the timeout (host time). Returns Busy, Ok, Moved, Timeout or Aborted; NotStarted before start().
  ENCODERLESS_ALWAYS_INLINE Status poll(uint32_t nowUs) {
    if (status_ == Status::Busy && reached(nowUs, deadlineUs_)) status_ = sawMotion_ ? Status::Moved : Status::Timeout;
    return status_;
  }
  ENCODERLESS_ALWAYS_INLINE Status status() const { return status_; }
  ENCODERLESS_ALWAYS_INLINE bool running() const { return status_ == Status::Busy; }

  /// Mean rate of the accepted window, deg/s (valid once status() is Ok).
  ENCODERLESS_ALWAYS_INLINE float biasDps() const {
    float sum = 0.0f;
    for (uint8_t i = 0; i < kSegments; ++i) sum += means_[i];
    return sum * (1.0f / float(kSegments));
  }
  /// Samples in the accepted window (its sensor time is this times the period).
  ENCODERLESS_ALWAYS_INLINE uint32_t windowSamples() const { return uint32_t(segLen_) * kSegments; }
  /// 1-sigma uncertainty of biasDps() as a drift, deg/min: the larger of the sample and the
  /// segment-mean estimates (the latter also sees slow wander and correlated noise). 0 unless Ok.
  float residualDriftDpm() const {
    if (status_ != Status::Ok) return 0.0f;
    const float n = float(kSegments), m = biasDps();
    float ss = 0.0f;
    for (uint8_t i = 0; i < kSegments; ++i) ss += (means_[i] - m) * (means_[i] - m);
    const float segVar = ss * (1.0f / (n - 1.0f));  // of the segment means
    const float a = sumV_ * (1.0f / n) / float(windowSamples()), b = segVar * (1.0f / n);
    const float w = a > b ? a : b;
    return w > 0.0f ? 60.0f * sqrtf(w) : 0.0f;
  }
  /// Windows thrown away so far.
  uint16_t restarts() const { return restarts_; }

 private:
  ENCODERLESS_AVR_NOINLINE void restart(bool motion) {
    if (restarts_ < 0xFFFF) ++restarts_;
    if (motion) sawMotion_ = true;
    segs_ = 0;
  }

  RestCalibrationConfig cfg_;
  float means_[kSegments] = {0, 0, 0, 0, 0, 0, 0, 0};  // of the window's segments so far, deg/s
  float sumV_ = 0.0f, lo_ = 0.0f, hi_ = 0.0f;           // sum of their variances; extremes of the means
  uint32_t deadlineUs_ = 0;
  uint16_t segLen_ = 1;
  uint16_t restarts_ = 0;
  uint8_t segs_ = 0;
  Status status_ = Status::NotStarted;
  bool sawMotion_ = false, settled_ = false;
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_REST_CALIBRATION_H
