// Relay auto-tuner (Astrom-Hagglund), faster than the thesis's gain search: the yaw-rate command
// is +d or -d by the sign of the heading error, the loop settles into a limit cycle, and after a
// few cycles Ku comes from the describing function of the relay and Tu from the cycle period. The
// first cycle is ignored; amplitude and period are averaged over the rest (a cycle runs from one
// switch up to the next).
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
#include <stddef.h>
#include <stdint.h>
#include <string.h>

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
  /// The configuration is kept in a compact form: the timeout to about 1 ms (at most 67 s),
  /// cycles and ignoreCycles as they are.
  explicit RelayAutotuner(const RelayAutotunerConfig& cfg = RelayAutotunerConfig()) {
    memset(static_cast<void*>(this), 0, sizeof *this);  // one call instead of a store per byte
    status_ = Status::NotStarted;
    d_ = cfg.relayRateDps;
    if (cfg.linearBandDeg > 0.0f) slope_ = cfg.relayRateDps / cfg.linearBandDeg;
    h_ = cfg.hysteresisDeg;
    maxErr_ = cfg.maxErrorDeg;
    cycles_ = cfg.cycles;
    ignore_ = cfg.ignoreCycles;
    if (cfg.useFundamental) flags_ = kFundamental;
    const float t = cfg.timeoutS * (1e6f / 1024.0f);
    if (t > 0.0f) timeout_ = t < 65535.0f ? uint16_t(t) : uint16_t(65535u);
  }

  /// Start at nowUs, relaying around targetDeg (deg; pass the current heading to tune in place).
  /// InvalidArgument if the configuration cannot work.
  Status begin(uint32_t nowUs, float targetDeg) {
    status_ = Status::InvalidArgument;
    // d > 0, h >= 0 (or -0) and finite, a finite slope, as integer tests of the bits
    const uint32_t hBits = bitsOf(h_);
    if (!isPositiveFinite(d_) || !(hBits < 0x7F800000UL || hBits == 0x80000000UL) || cycles_ == 0 ||
        !isFiniteF(targetDeg) || !isFiniteF(slope_))
      return status_;
    status_ = Status::Busy;
    target_ = targetDeg;
    startUs_ = cycleStartUs_ = lastSampleUs_ = nowUs;
    flags_ = uint8_t((flags_ & kFundamental) | kRelayUp);  // kick: turn CCW first
    // The run's counters and sums are the last members: one memset clears them.
    memset(static_cast<void*>(&cycle_), 0, sizeof *this - offsetof(RelayAutotuner, cycle_));
    return status_;
  }

  /// Feed time and heading (deg); returns the yaw-rate command (deg/s; 0 once done). Blocks on
  /// nothing. A non-finite heading changes nothing and returns the relay's full command.
  float update(uint32_t nowUs, float headingDeg) {
    if (status_ != Status::Busy) return 0.0f;
    const uint32_t dtUs = elapsedUs(nowUs, lastSampleUs_);
    lastSampleUs_ = nowUs;
    if ((elapsedUs(nowUs, startUs_) >> 10) >= timeout_)
      return finish(amplitudes_ == 0 ? Status::NoOscillation : Status::Timeout);
    if (isFiniteF(headingDeg)) {
      const float e = angleDiffDeg(target_, headingDeg);
      const uint32_t eMag = magnitudeBits(e);
      if (eMag > magnitudeBits(maxErr_)) return finish(Status::OutOfRange);
      if (flags_ & kFundamental) {
        accumulateHarmonic(nowUs, dtUs, e);
      } else {
        m0_ = maxOf(m0_, e);
        m1_ = minOf(m1_, e);
      }
      // The error is target - heading: a positive error needs a CCW (positive) rate. The relay
      // switches when the error is beyond +-h on the side it is not yet pushing against.
      const bool negative = (bitsOf(e) >> 31) != 0;
      if (eMag > bitsOf(h_) && negative == ((flags_ & kRelayUp) != 0)) {
        if (negative) {
          flags_ = uint8_t((flags_ & ~kRelayUp) | kHaveDown);
        } else {
          flags_ = uint8_t(flags_ | kRelayUp);
          if (closeCycle(nowUs)) return 0.0f;
        }
      }
      // The kick (until the first switch down) is the full +d in either mode.
      if (bitsOf(slope_) != 0 && (flags_ & kHaveDown)) {
        const float out = slope_ * e;
        return magnitudeBits(out) > bitsOf(d_) ? __builtin_copysignf(d_, out) : out;
      }
    }
    return flags_ & kRelayUp ? d_ : -d_;
  }

  void abort() {
    if (status_ == Status::Busy) finish(Status::Aborted);
  }
  /// True once finished, and before begin().
  ENCODERLESS_ALWAYS_INLINE bool isDone() const { return status_ != Status::Busy; }
  /// Busy, then Ok, NoOscillation (never switched back), Timeout, OutOfRange or Aborted.
  ENCODERLESS_ALWAYS_INLINE Status status() const { return status_; }
  /// Full cycles seen so far (the ignored ones included).
  ENCODERLESS_ALWAYS_INLINE uint8_t cycles() const { return cycle_; }

  /// Ku (1/s), Tu (s) and the gains for a rule; zero gains unless status is Ok. amplitudeDeg is
  /// the amplitude a the Ku formula used (first harmonic, or half the peak-to-peak error).
  TuningResult result(TuningRule rule = TuningRule::TyreusLuybenPid) const {
    TuningResult r;
    r.status = status_;
    r.ultimateGain = 0.0f;
    r.ultimatePeriodS = 0.0f;
    r.amplitudeDeg = kuAmplitude();
    r.durationS = elapsedS(lastSampleUs_, startUs_);
    r.trials = amplitudes_;
    if (status_ == Status::Ok) {
      const float a = r.amplitudeDeg;
      if (slope_ > 0.0f) {
        const float q = minOf(d_ / (slope_ * a), 1.0f);  // b/a; a <= b: the cycle stayed inside the band
        r.ultimateGain = (2.0f / kPi) * slope_ * (asinf(q) + q * sqrtf(1.0f - q * q));
      } else {
        r.ultimateGain = (4.0f / kPi) * d_ / sqrtf(a * a - h_ * h_);
      }
      r.ultimatePeriodS = float(periodSumUs_) * 1e-6f / float(amplitudes_);
    }
    applyRule(r, rule);
    return r;
  }

 private:
  enum : uint8_t { kFundamental = 1, kHaveDown = 2, kRelayUp = 4 };

  // A switch up closes a cycle that began at the previous one (one max, one min inside): after
  // the ignored ones, its amplitude and period count. Returns true when that finished the run.
  ENCODERLESS_ALWAYS_INLINE bool closeCycle(uint32_t nowUs) {
    const uint32_t pUs = elapsedUs(nowUs, cycleStartUs_);
    const float p = float(pUs);
    if (cycle_ > ignore_) {
      // first harmonic: (2/P) |integral e exp(-i w t) dt|, or half the peak-to-peak error
      ampSum_ += flags_ & kFundamental ? 2.0f * sqrtf(m0_ * m0_ + m1_ * m1_) / p : 0.5f * (m0_ - m1_);
      periodSumUs_ += pUs;
      ++amplitudes_;
    }
    if (cycle_ > 0) omega_ = kTwoPi / p;
    cycleStartUs_ = nowUs;
    m0_ = m1_ = 0.0f;  // a full cycle has errors of both signs, so 0 starts its max and min
    if (cycle_ < 255) ++cycle_;
    if (amplitudes_ < cycles_) return false;
    finish(magnitudeBits(kuAmplitude()) > bitsOf(h_) ? Status::Ok : Status::NoOscillation);
    return true;
  }

  // Fourier moments of the error at the previous cycle's frequency (rad/us; rectangle rule at the
  // call rate); a gap of more than half a cycle is left out.
  ENCODERLESS_ALWAYS_INLINE void accumulateHarmonic(uint32_t nowUs, uint32_t dtUs, float e) {
    const float dt = float(dtUs);
    if (bitsOf(omega_) == 0 || dt * omega_ > kPi) return;
    const float ph = float(elapsedUs(nowUs, cycleStartUs_)) * omega_;
    const float w = e * dt;
    m0_ += w * cosf(ph);
    m1_ += w * sinf(ph);
  }

  // The amplitude a of the Ku formulas, deg (averaged over the measured cycles).
  float kuAmplitude() const { return amplitudes_ ? ampSum_ / float(amplitudes_) : 0.0f; }

  ENCODERLESS_ALWAYS_INLINE float finish(Status s) {
    status_ = s;
    return 0.0f;
  }

  // All zero from the constructor, and plain scalars (trivially copyable: SelfCalibration keeps
  // one in a union and starts it by assignment).
  float d_;                // relay amplitude, deg/s
  float slope_;            // d / linear band (deg/s per deg), 0: relay with hysteresis
  float h_;                // hysteresis, deg
  float maxErr_;           // deg
  uint16_t timeout_;       // 1024 us units
  uint8_t cycles_, ignore_;
  Status status_;
  uint8_t flags_;
  uint32_t startUs_, cycleStartUs_, lastSampleUs_;
  float target_;
  // cleared by begin(), from here to the end
  uint8_t cycle_, amplitudes_;
  uint32_t periodSumUs_;   // periods of the measured cycles
  float ampSum_;           // amplitudes of the measured cycles, deg
  float omega_;            // 2 pi / the last cycle's period, rad/us
  float m0_, m1_;          // this cycle's Fourier moments (deg us), or its max and min error (deg)
};

}  // namespace encoderless

#endif  // ENCODERLESS_CONTROL_RELAY_AUTOTUNER_H
