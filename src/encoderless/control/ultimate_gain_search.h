// The thesis's PID auto-tune (step D), non-blocking: a P-only heading loop starts with Kp at "full
// speed at 1 deg of error", is perturbed by a +-45 deg target step, runs ~2 s, and if the
// oscillation is sustained Kp is divided by 1.5 and the next trial starts. Fixed here: Tu comes
// from the timestamps of both maxima and minima with the first cycle ignored; peaks must leave a
// noise band; "sustained" also means "not decaying" (judged on the last few cycles, so the
// step's larger first peaks do not count as decay); once a trial stops oscillating the boundary
// is bisected a few times; a first trial that does not oscillate ends in NoOscillation (no NaN);
// trials, heading excursion and total time are bounded.
#ifndef ENCODERLESS_CONTROL_ULTIMATE_GAIN_SEARCH_H
#define ENCODERLESS_CONTROL_ULTIMATE_GAIN_SEARCH_H

#include <math.h>
#include <stdint.h>

#include "../core/angle.h"
#include "../core/numeric.h"
#include "../core/ring_buffer.h"
#include "../core/status.h"
#include "../core/timing.h"
#include "tuning_rules.h"

namespace encoderless {

struct UltimateGainSearchConfig {
  float maxRateDps = 0.0f;      ///< full yaw rate, deg/s (required; e.g. Mixer::maxYawRateDps())
  float startErrorDeg = 1.0f;   ///< the first Kp gives full rate at this error
  float stepDeg = 45.0f;        ///< target step of each trial, deg (alternating sign)
  float trialS = 2.0f;          ///< length of one trial, s
  float restS = 0.2f;           ///< motors stopped between trials, s
  float gainDivisor = 1.5f;     ///< Kp /= this after a sustained trial
  float noiseBandDeg = 1.0f;    ///< a zero crossing needs the error to go past +-this
  uint8_t minHalfCycles = 5;    ///< completed half-cycles a sustained trial needs (after the first cycle)
  float sustainRatio = 0.9f;    ///< over the last (up to) 4 cycles peaks may shrink by at most this per cycle
                                ///< (0: no decay test, a trial judged by its crossings alone, as the thesis did)
  uint8_t refineSteps = 2;      ///< bisections of [non-oscillating, oscillating] gain (0 = thesis)
  uint8_t maxTrials = 14;       ///< bound on trials, refinements included
  float maxErrorDeg = 120.0f;   ///< abort (OutOfRange) if the heading error grows past this
  float timeoutS = 60.0f;       ///< abort (Timeout) after this long
};

class UltimateGainSearch {
 public:
  explicit UltimateGainSearch(const UltimateGainSearchConfig& cfg = UltimateGainSearchConfig()) : cfg_(cfg) {}

  /// Start at nowUs with the current heading (deg, continuous or wrapped). InvalidArgument if the
  /// configuration cannot work (no max rate, bad divisor...).
  Status begin(uint32_t nowUs, float headingDeg) {
    status_ = Status::InvalidArgument;
    done_ = true;
    output_ = 0.0f;
    if (!(cfg_.maxRateDps > 0.0f) || !(cfg_.startErrorDeg > 0.0f) || !(cfg_.gainDivisor > 1.0f) ||
        !(cfg_.trialS > 0.0f) || !isFiniteF(headingDeg) || cfg_.maxTrials == 0)
      return status_;
    status_ = Status::Busy;
    done_ = false;
    startUs_ = lastUs_ = nowUs;
    gain_ = cfg_.maxRateDps / cfg_.startErrorDeg;
    sustainedGain_ = 0.0f;
    failedGain_ = 0.0f;
    sustainedPeriodS_ = 0.0f;
    sustainedAmplitudeDeg_ = 0.0f;
    trials_ = 0;
    refinements_ = 0;
    direction_ = 1;
    startTrial(nowUs, headingDeg);
    return status_;
  }

  /// Feed the time and heading (deg); returns the yaw-rate command (deg/s, CCW positive; 0 while
  /// resting and once done). Call at the control rate (tens of Hz). Blocks on nothing.
  float update(uint32_t nowUs, float headingDeg) {
    if (done_) return 0.0f;
    lastUs_ = nowUs;
    if (elapsedS(nowUs, startUs_) > cfg_.timeoutS) return finish(Status::Timeout);
    if (!isFiniteF(headingDeg)) return output_;  // skip a bad sample, keep the last command
    if (resting_) {
      if (elapsedS(nowUs, trialStartUs_) < cfg_.restS) return 0.0f;
      startTrial(nowUs, headingDeg);
    }
    const float e = angleDiffDeg(target_, headingDeg);
    if (absOf(e) > cfg_.maxErrorDeg) return finish(Status::OutOfRange);
    track(nowUs, e);
    if (elapsedS(nowUs, trialStartUs_) >= cfg_.trialS) {
      endTrial(nowUs);
      return output_;
    }
    output_ = clamp(gain_ * e, -cfg_.maxRateDps, cfg_.maxRateDps);
    return output_;
  }

  /// Stop early (the caller stops the motors); status becomes Aborted.
  void abort() {
    if (!done_) finish(Status::Aborted);
  }

  bool isDone() const { return done_; }
  /// Busy while running; then Ok, NoOscillation (not even the first gain oscillated), OutOfRange,
  /// Timeout (time or trial bound ran out before the boundary was found), Aborted.
  Status status() const { return status_; }
  /// Gain of the trial now running (1/s).
  float currentGain() const { return gain_; }
  uint8_t trials() const { return trials_; }
  /// Heading the current trial steers to (deg).
  float targetDeg() const { return target_; }

  /// Ku, Tu and the gains for a rule. Ku is the geometric middle of the last bracket between a
  /// gain that oscillated and one that did not; Tu is from the lowest gain that still oscillated.
  TuningResult result(TuningRule rule = TuningRule::TyreusLuybenPid) const {
    TuningResult r;
    r.status = status_;
    r.ultimateGain = 0.0f;
    r.ultimatePeriodS = 0.0f;
    r.amplitudeDeg = sustainedAmplitudeDeg_;
    r.durationS = durationS_;
    r.trials = trials_;
    if (status_ == Status::Ok) {
      r.ultimateGain = sqrtf(sustainedGain_ * failedGain_);
      r.ultimatePeriodS = sustainedPeriodS_;
    }
    applyRule(r, rule);
    return r;
  }

 private:
  void startTrial(uint32_t nowUs, float headingDeg) {
    resting_ = false;
    trialStartUs_ = nowUs;
    target_ = headingDeg + float(direction_) * cfg_.stepDeg;
    direction_ = int8_t(-direction_);
    ++trials_;
    sign_ = 1;  // the error starts at +-stepDeg; set from the first sample
    firstSample_ = true;
    halfCycles_ = 0;
    peakAbs_ = 0.0f;
    peakUs_ = nowUs;
    periodSumS_ = 0.0f;
    periodCount_ = 0;
    recent_.clear();
    lateA_ = lateB_ = 0.0f;
    prevPeakUs_[0] = prevPeakUs_[1] = 0;
  }

  // Half-cycle bookkeeping: a half-cycle ends when the error crosses the noise band to the other
  // side; its peak is the largest |error| inside it, with its time stamp.
  void track(uint32_t nowUs, float e) {
    if (firstSample_) {
      sign_ = e >= 0.0f ? int8_t(1) : int8_t(-1);
      firstSample_ = false;
    }
    if (absOf(e) > peakAbs_ && signOf(e) == sign_) {
      peakAbs_ = absOf(e);
      peakUs_ = nowUs;
    }
    const bool crossed = sign_ > 0 ? e < -cfg_.noiseBandDeg : e > cfg_.noiseBandDeg;
    if (!crossed) return;
    // Half-cycle 0 is the approach to the new target, 1 and 2 the first cycle: ignored.
    if (halfCycles_ >= 3) {
      const uint8_t k = uint8_t(halfCycles_ - 3);  // index among retained peaks
      if (k >= 2) {
        // same kind of extremum two half-cycles back: one full period
        periodSumS_ += elapsedS(peakUs_, prevPeakUs_[k & 1u]);
        ++periodCount_;
      }
      prevPeakUs_[k & 1u] = peakUs_;
      recent_.push(peakAbs_);
      lateA_ = lateB_;
      lateB_ = peakAbs_;
    }
    if (halfCycles_ < 255) ++halfCycles_;
    sign_ = int8_t(-sign_);
    peakAbs_ = absOf(e);
    peakUs_ = nowUs;
  }

  bool sustained() const {
    const uint8_t retained = halfCycles_ > 3 ? uint8_t(halfCycles_ - 3) : uint8_t(0);
    if (retained < cfg_.minHalfCycles || periodCount_ == 0) return false;
    // Decay over the newest peaks only (up to 8 half-cycles): a decaying oscillation shrinks
    // steadily, a sustained one (or a limit cycle settling after the step's larger first peaks)
    // not in its late cycles.
    const uint8_t n = recent_.size();
    const float oldest = recent_[0] + recent_[1], newest = recent_[uint8_t(n - 2)] + recent_[uint8_t(n - 1)];
    return newest >= oldest * powf(cfg_.sustainRatio, 0.5f * float(n - 2));
  }

  void endTrial(uint32_t nowUs) {
    output_ = 0.0f;
    const bool ok = sustained();
    if (ok) {
      sustainedGain_ = gain_;
      sustainedPeriodS_ = periodSumS_ / float(periodCount_);
      sustainedAmplitudeDeg_ = 0.5f * (lateA_ + lateB_);
    } else {
      failedGain_ = gain_;
    }
    if (sustainedGain_ == 0.0f) {  // the very first gain did not oscillate
      finish(Status::NoOscillation);
      return;
    }
    if (failedGain_ > 0.0f) {
      if (refinements_ >= cfg_.refineSteps) {
        finish(Status::Ok);
        return;
      }
      ++refinements_;
      gain_ = sqrtf(sustainedGain_ * failedGain_);
    } else {
      gain_ /= cfg_.gainDivisor;
    }
    if (trials_ >= cfg_.maxTrials) {
      finish(Status::Timeout);
      return;
    }
    resting_ = true;
    trialStartUs_ = nowUs;  // the rest is timed from here
  }

  float finish(Status s) {
    status_ = s;
    done_ = true;
    output_ = 0.0f;
    durationS_ = elapsedS(lastUs_, startUs_);
    return 0.0f;
  }

  UltimateGainSearchConfig cfg_;
  Status status_ = Status::NotStarted;
  bool done_ = false;
  bool resting_ = false;
  bool firstSample_ = true;
  int8_t direction_ = 1;
  int8_t sign_ = 1;
  uint8_t trials_ = 0;
  uint8_t refinements_ = 0;
  uint8_t halfCycles_ = 0;
  uint8_t periodCount_ = 0;
  uint32_t startUs_ = 0;
  uint32_t lastUs_ = 0;
  uint32_t trialStartUs_ = 0;
  uint32_t peakUs_ = 0;
  uint32_t prevPeakUs_[2] = {0, 0};
  float gain_ = 0.0f;
  float target_ = 0.0f;
  float output_ = 0.0f;
  float peakAbs_ = 0.0f;
  float periodSumS_ = 0.0f;
  RingBuffer<float, 8> recent_;  // the newest retained peaks, deg
  float lateA_ = 0.0f, lateB_ = 0.0f;
  float sustainedGain_ = 0.0f;
  float failedGain_ = 0.0f;
  float sustainedPeriodS_ = 0.0f;
  float sustainedAmplitudeDeg_ = 0.0f;
  float durationS_ = 0.0f;
};

}  // namespace encoderless

#endif  // ENCODERLESS_CONTROL_ULTIMATE_GAIN_SEARCH_H
