// Relay auto-tuner (Astrom-Hagglund), faster than the thesis's gain search: the yaw-rate command
// switches between +d and -d whenever the heading error leaves a hysteresis band +-h around the
// target, the loop settles into a limit cycle, and after a few cycles
//   Ku = 4 d / (pi * sqrt(a^2 - h^2)),  Tu = the cycle period,
// where a is the error amplitude (the square root corrects the describing function for the
// hysteresis). The first cycle is ignored; amplitude and period are averaged over the rest, the
// period from both switching directions.
#ifndef ENCODERLESS_CONTROL_RELAY_AUTOTUNER_H
#define ENCODERLESS_CONTROL_RELAY_AUTOTUNER_H

#include <math.h>
#include <stdint.h>

#include "../core/angle.h"
#include "../core/numeric.h"
#include "../core/status.h"
#include "../core/timing.h"
#include "tuning_rules.h"

namespace encoderless {

struct RelayAutotunerConfig {
  float relayRateDps = 0.0f;   ///< relay amplitude d, deg/s of yaw rate (required; ~3/4 of the max)
  float hysteresisDeg = 0.5f;  ///< h: the error must leave +-h to switch (above the heading noise)
  uint8_t cycles = 4;          ///< cycles measured after the ignored first one
  uint8_t ignoreCycles = 1;    ///< full cycles left out after the kick (the start-up transient)
  float maxErrorDeg = 60.0f;   ///< abort (OutOfRange) if the error grows past this
  float timeoutS = 15.0f;      ///< abort (Timeout / NoOscillation) after this long
  /// a = amplitude of the error's first harmonic (what the describing function is defined on);
  /// false: half the peak-to-peak error, the classic choice, ~20 % low in Ku on a triangular cycle.
  bool useFundamental = true;
};

class RelayAutotuner {
 public:
  explicit RelayAutotuner(const RelayAutotunerConfig& cfg = RelayAutotunerConfig()) : cfg_(cfg) {}

  /// Start at nowUs, relaying around targetDeg (deg; pass the current heading to tune in place).
  /// InvalidArgument if the configuration cannot work.
  Status begin(uint32_t nowUs, float targetDeg) {
    done_ = true;
    status_ = Status::InvalidArgument;
    output_ = 0.0f;
    if (!(cfg_.relayRateDps > 0.0f) || !(cfg_.hysteresisDeg >= 0.0f) || cfg_.cycles == 0 || !isFiniteF(targetDeg))
      return status_;
    done_ = false;
    status_ = Status::Busy;
    target_ = targetDeg;
    startUs_ = lastUs_ = nowUs;
    relay_ = 1;  // kick: turn CCW first
    output_ = cfg_.relayRateDps;
    cycle_ = 0;
    haveUp_ = haveDown_ = false;
    cycleMax_ = -1e30f;
    cycleMin_ = 1e30f;
    periodSumS_ = 0.0f;
    periods_ = 0;
    amplitudeSum_ = 0.0f;
    harmonicSum_ = 0.0f;
    hc_ = hs_ = 0.0f;
    cyclePeriodS_ = 0.0f;
    cycleStartUs_ = lastSampleUs_ = nowUs;
    amplitudes_ = 0;
    return status_;
  }

  /// Feed time and heading (deg); returns the yaw-rate command (deg/s; 0 once done). Blocks on nothing.
  float update(uint32_t nowUs, float headingDeg) {
    if (done_) return 0.0f;
    lastUs_ = nowUs;
    if (elapsedS(nowUs, startUs_) > cfg_.timeoutS)
      return finish(periods_ == 0 ? Status::NoOscillation : Status::Timeout);
    if (!isFiniteF(headingDeg)) return output_;
    const float e = angleDiffDeg(target_, headingDeg);
    if (absOf(e) > cfg_.maxErrorDeg) return finish(Status::OutOfRange);
    if (e > cycleMax_) cycleMax_ = e;
    if (e < cycleMin_) cycleMin_ = e;
    accumulateHarmonic(nowUs, e);

    // The error is target - heading: a positive error needs a CCW (positive) rate.
    if (relay_ < 0 && e > cfg_.hysteresisDeg) {
      relay_ = 1;
      switched(nowUs, true);
    } else if (relay_ > 0 && e < -cfg_.hysteresisDeg) {
      relay_ = -1;
      switched(nowUs, false);
    }
    if (done_) return 0.0f;
    output_ = float(relay_) * cfg_.relayRateDps;
    return output_;
  }

  void abort() {
    if (!done_) finish(Status::Aborted);
  }
  bool isDone() const { return done_; }
  /// Busy, then Ok, NoOscillation (never switched back), Timeout, OutOfRange or Aborted.
  Status status() const { return status_; }
  /// Full cycles seen so far (the ignored ones included).
  uint8_t cycles() const { return cycle_; }

  /// Ku (1/s), Tu (s) and the gains for a rule; zero gains unless status is Ok.
  TuningResult result(TuningRule rule = TuningRule::TyreusLuybenPid) const {
    TuningResult r;
    r.status = status_;
    r.ultimateGain = 0.0f;
    r.ultimatePeriodS = 0.0f;
    r.amplitudeDeg = amplitudes_ ? amplitudeSum_ / float(amplitudes_) : 0.0f;
    r.durationS = durationS_;
    r.trials = uint8_t(amplitudes_);
    if (status_ == Status::Ok) {
      const float a = cfg_.useFundamental ? harmonicSum_ / float(amplitudes_) : r.amplitudeDeg;
      const float h = cfg_.hysteresisDeg;
      r.ultimateGain = 4.0f * cfg_.relayRateDps / (kPi * sqrtf(a * a - h * h));
      r.ultimatePeriodS = periodSumS_ / float(periods_);
    }
    applyRule(r, rule);
    return r;
  }

 private:
  // A switch to +d closes a cycle (max/min of the error over it give the amplitude); the period is
  // measured between switches of the same direction, both directions.
  void switched(uint32_t nowUs, bool up) {
    uint32_t& last = up ? lastUpUs_ : lastDownUs_;
    bool& have = up ? haveUp_ : haveDown_;
    uint8_t& lastCycle = up ? lastUpCycle_ : lastDownCycle_;
    // A period counts only if it starts after the ignored start-up cycles.
    if (have && lastCycle > cfg_.ignoreCycles) {
      periodSumS_ += elapsedS(nowUs, last);
      ++periods_;
    }
    last = nowUs;
    have = true;
    lastCycle = cycle_;
    if (!up) return;
    // An up-switch closes a cycle that began at the previous up-switch (one max, one min inside).
    if (cycle_ > cfg_.ignoreCycles) {
      amplitudeSum_ += 0.5f * (cycleMax_ - cycleMin_);
      const float p = elapsedS(nowUs, cycleStartUs_);
      // first-harmonic amplitude of e over the cycle: (2/P) |integral e exp(-i w t) dt|
      if (p > 0.0f) harmonicSum_ += 2.0f / p * sqrtf(hc_ * hc_ + hs_ * hs_);
      ++amplitudes_;
    }
    if (cycle_ > 0) cyclePeriodS_ = elapsedS(nowUs, cycleStartUs_);
    cycleStartUs_ = nowUs;
    hc_ = hs_ = 0.0f;
    cycleMax_ = -1e30f;
    cycleMin_ = 1e30f;
    if (haveDown_ && cycle_ < 255) ++cycle_;
    if (amplitudes_ >= cfg_.cycles) {
      const float a = amplitudeSum_ / float(amplitudes_);
      finish(a > cfg_.hysteresisDeg && periods_ > 0 ? Status::Ok : Status::NoOscillation);
    }
  }

  // Fourier moments of the error at the previous cycle's frequency (rectangle rule at the call rate).
  void accumulateHarmonic(uint32_t nowUs, float e) {
    const float dt = elapsedS(nowUs, lastSampleUs_);
    lastSampleUs_ = nowUs;
    if (!(cyclePeriodS_ > 0.0f) || dt <= 0.0f || dt > 0.5f * cyclePeriodS_) return;
    const float ph = kTwoPi * elapsedS(nowUs, cycleStartUs_) / cyclePeriodS_;
    hc_ += e * cosf(ph) * dt;
    hs_ += e * sinf(ph) * dt;
  }

  float finish(Status s) {
    status_ = s;
    done_ = true;
    output_ = 0.0f;
    durationS_ = elapsedS(lastUs_, startUs_);
    return 0.0f;
  }

  RelayAutotunerConfig cfg_;
  Status status_ = Status::NotStarted;
  bool done_ = false;
  bool haveUp_ = false, haveDown_ = false;
  int8_t relay_ = 1;
  uint8_t cycle_ = 0;
  uint8_t lastUpCycle_ = 0, lastDownCycle_ = 0;
  uint8_t periods_ = 0;
  uint8_t amplitudes_ = 0;
  uint32_t startUs_ = 0, lastUs_ = 0;
  uint32_t lastUpUs_ = 0, lastDownUs_ = 0;
  float target_ = 0.0f;
  float output_ = 0.0f;
  float cycleMax_ = 0.0f, cycleMin_ = 0.0f;
  float periodSumS_ = 0.0f;
  float amplitudeSum_ = 0.0f;
  float harmonicSum_ = 0.0f;
  float hc_ = 0.0f, hs_ = 0.0f;
  float cyclePeriodS_ = 0.0f;
  uint32_t cycleStartUs_ = 0, lastSampleUs_ = 0;
  float durationS_ = 0.0f;
};

}  // namespace encoderless

#endif  // ENCODERLESS_CONTROL_RELAY_AUTOTUNER_H
