// Relay auto-tuner (Astrom-Hagglund), faster than the thesis's gain search: the yaw-rate command
// is +d or -d by the sign of the heading error, the loop settles into a limit cycle, and after a
// few cycles Ku comes from the describing function of the relay and Tu from the cycle period. The
// first cycle is ignored; amplitude and period are averaged over the rest, the period between
// switches of the same direction (both directions).
//
// Two relays:
//  - with hysteresis (linearBandDeg = 0): switch when the error leaves +-h;
//      Ku = 4 d / (pi sqrt(a^2 - h^2))   (the square root corrects the magnitude for h).
//    The hysteresis moves the cycle off the -180 deg crossing by asin(h/a), and in a loop whose
//    output the servos sample at 50 Hz the cycle locks to a few frames: in the virtual GNBot its Ku
//    jumped between 50 and 175 (the gain search: 105-113) as h went from 0.1 to 0.5 deg.
//  - with a proportional band (linearBandDeg = b > 0, the default): the output is d*e/b clamped
//    to +-d, a saturation, whose describing function is real, so the cycle sits at the -180 deg
//    crossing; h then only debounces the cycle detection;
//      Ku = (2 d / (pi b)) (asin(b/a) + (b/a) sqrt(1 - (b/a)^2))   (-> 4 d / (pi a) for a >> b).
//    The band's slope d/b must be well above Ku (as the search's first gain is): d = half the full
//    rate and b = 0.5 deg give the slope "full rate at 1 deg". In the virtual GNBot this agreed with
//    the gain search within 5 % on four robot variants.
// a is the amplitude of the error's first harmonic over each cycle (what the describing function
// is defined on), or half the peak-to-peak error with useFundamental = false.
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
  float relayRateDps = 0.0f;   ///< relay amplitude d, deg/s of yaw rate (required; half the full rate)
  float linearBandDeg = 0.5f;  ///< b: proportional band of the relay, deg (0: pure relay with hysteresis)
  float hysteresisDeg = 0.3f;  ///< h: the error must leave +-h to count (or, with b = 0, to switch)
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
    // The kick (until the first switch down) is the full +d in either mode.
    output_ = cfg_.linearBandDeg > 0.0f && haveDown_
                  ? clamp(cfg_.relayRateDps * e / cfg_.linearBandDeg, -cfg_.relayRateDps, cfg_.relayRateDps)
                  : float(relay_) * cfg_.relayRateDps;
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
      const float a = kuAmplitude();
      const float d = cfg_.relayRateDps, h = cfg_.hysteresisDeg, b = cfg_.linearBandDeg;
      if (b > 0.0f) {
        const float q = minOf(b / a, 1.0f);  // a <= b: the cycle stayed inside the band, gain d/b
        r.ultimateGain = 2.0f * d / (kPi * b) * (asinf(q) + q * sqrtf(1.0f - q * q));
      } else {
        r.ultimateGain = 4.0f * d / (kPi * sqrtf(a * a - h * h));
      }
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
    if (amplitudes_ >= cfg_.cycles)
      finish(kuAmplitude() > cfg_.hysteresisDeg && periods_ > 0 ? Status::Ok : Status::NoOscillation);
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

  // The amplitude a of the Ku formulas, deg (averaged over the measured cycles).
  float kuAmplitude() const {
    if (amplitudes_ == 0) return 0.0f;
    return (cfg_.useFundamental ? harmonicSum_ : amplitudeSum_) / float(amplitudes_);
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
