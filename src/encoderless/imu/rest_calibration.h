// Gyro bias at rest as a non-blocking procedure: the mean of the rate over a window of sensor time,
// accepted only if the window looks still. "Still" is judged three ways, because a gyro cannot see a
// perfectly constant rotation: the sample spread (bumps, vibration), the spread of the means of
// eight equal segments of the window (slow pushes), and a plausible magnitude (the MPU6050's
// zero-rate offset is within +-20 deg/s). A window that fails any of them starts again; after the
// timeout the procedure gives up with Moved (it kept seeing motion) or Timeout (no or unsettled data).
#ifndef ENCODERLESS_IMU_REST_CALIBRATION_H
#define ENCODERLESS_IMU_REST_CALIBRATION_H

#include <math.h>
#include <stdint.h>

#include "../core/stats.h"
#include "../core/status.h"
#include "../core/timing.h"

namespace encoderless {

struct RestCalibrationConfig {
  float windowS = 8.0f;              ///< sensor time averaged, s (bias error ~ noise / sqrt(window))
  float timeoutS = 30.0f;            ///< give up after this much host time, s
  float maxStdDps = 0.5f;            ///< per-sample standard deviation above this = moved, deg/s
  float maxSegmentSpreadDps = 0.1f;  ///< max - min of the eight segment means above this = moved
  float maxAbsRateDps = 25.0f;       ///< a mean beyond this is no zero-rate offset = moved
  /// If > 0, the window is accepted only when |mean| <= this (deg/s). Used in DMP mode, where the
  /// DMP removes the bias itself and the window must wait for its start-up transient to end.
  float settledDps = 0.0f;
};

class RestCalibration {
 public:
  static const uint8_t kSegments = 8;

  /// Settings used by start().
  RestCalibrationConfig& config() { return cfg_; }

  /// Starts (or restarts) the procedure at host time nowUs with config(); settledDps > 0 and
  /// minTimeoutS override config() for this run only (DMP mode). Blocks on nothing.
  void start(uint32_t nowUs, float settledDps = 0.0f, float minTimeoutS = 0.0f) {
    settledDps_ = settledDps > 0.0f ? settledDps : cfg_.settledDps;
    timeoutS_ = cfg_.timeoutS > minTimeoutS ? cfg_.timeoutS : minTimeoutS;
    startUs_ = nowUs;
    status_ = Status::Busy;
    restarts_ = 0;
    sawMotion_ = false;
    clearWindow();
  }
  /// Stops a running procedure; status becomes Aborted.
  void abort() {
    if (status_ == Status::Busy) status_ = Status::Aborted;
  }

  /// One rate sample (deg/s, bias not removed) covering dtS seconds of sensor time.
  void addSample(float rateDps, float dtS) {
    if (status_ != Status::Busy) return;
    all_.add(rateDps);
    segSum_ += rateDps;
    ++segN_;
    segS_ += dtS;
    windowS_ += dtS;
    // Half a sample of slack: float sums of the period land just below the segment length.
    if (segS_ + 0.5f * dtS >= cfg_.windowS / float(kSegments)) endSegment();
  }

  /// Checks the timeout (host time). Returns Busy, Ok, Moved, Timeout or Aborted; NotStarted before start().
  Status poll(uint32_t nowUs) {
    if (status_ == Status::Busy && elapsedS(nowUs, startUs_) >= timeoutS_)
      status_ = sawMotion_ ? Status::Moved : Status::Timeout;
    return status_;
  }
  Status status() const { return status_; }
  bool running() const { return status_ == Status::Busy; }

  /// Mean rate of the accepted window, deg/s (valid once status() is Ok).
  float biasDps() const { return bias_; }
  /// Sensor time of the accepted window, s.
  float windowS() const { return acceptedS_; }
  /// 1-sigma uncertainty of biasDps() as a drift, deg/min: the larger of the sample and the
  /// segment-mean estimates (the latter also sees slow wander and correlated noise).
  float residualDriftDpm() const { return residualDpm_; }
  /// Per-sample standard deviation of the accepted window, deg/s.
  float noiseDps() const { return noise_; }
  /// Windows thrown away so far.
  uint16_t restarts() const { return restarts_; }

 private:
  void clearWindow() {
    all_.reset();
    segs_.reset();
    segSum_ = 0.0f;
    segN_ = 0;
    segS_ = 0.0f;
    windowS_ = 0.0f;
    segMin_ = 1e30f;
    segMax_ = -1e30f;
  }
  void restart(bool motion) {
    ++restarts_;
    if (motion) sawMotion_ = true;
    clearWindow();
  }
  void endSegment() {
    const float m = segSum_ / float(segN_);
    segs_.add(m);
    if (m < segMin_) segMin_ = m;
    if (m > segMax_) segMax_ = m;
    segSum_ = 0.0f;
    segN_ = 0;
    segS_ = 0.0f;
    if (all_.stddev() > cfg_.maxStdDps || segMax_ - segMin_ > cfg_.maxSegmentSpreadDps ||
        fabsf(all_.mean()) > cfg_.maxAbsRateDps) {
      restart(true);
      return;
    }
    if (segs_.count() < kSegments) return;
    if (settledDps_ > 0.0f && fabsf(all_.mean()) > settledDps_) {
      restart(false);
      return;
    }
    bias_ = all_.mean();
    noise_ = all_.stddev();
    acceptedS_ = windowS_;
    const float a = noise_ / sqrtf(float(all_.count()));
    const float b = segs_.stddev() / sqrtf(float(kSegments));
    residualDpm_ = 60.0f * (a > b ? a : b);
    status_ = Status::Ok;
  }

  RestCalibrationConfig cfg_;
  RunningStats all_, segs_;
  float settledDps_ = 0.0f, timeoutS_ = 0.0f;
  float segSum_ = 0.0f, segS_ = 0.0f, windowS_ = 0.0f;
  float segMin_ = 0.0f, segMax_ = 0.0f;
  uint16_t segN_ = 0;
  uint16_t restarts_ = 0;
  uint32_t startUs_ = 0;
  Status status_ = Status::NotStarted;
  bool sawMotion_ = false;
  float bias_ = 0.0f, noise_ = 0.0f, acceptedS_ = 0.0f, residualDpm_ = 0.0f;
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_REST_CALIBRATION_H
