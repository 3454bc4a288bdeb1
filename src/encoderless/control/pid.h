// PID controller with the time step passed in. Derivative on the measurement (a set-point step
// gives no kick) with an optional first-order low-pass; the integrator is kept in output units (a
// gain change does not bump the output), is capped, and may only shrink while the output is
// saturated, either by the PID's own limit or by the output stage (the mixer's yawSaturated).
// Heading mode wraps the error to (-180, 180] deg and differentiates the wrapped heading change.
//
// Size: the state is what the next step needs (no copies of the P term or of a held output: the
// bumpless hand-over parks the output in the integrator), "no limit" is stored as +inf so every
// limit test is one comparison, and the derivative filter's time constant is a 1 ms count.
#ifndef ENCODERLESS_CONTROL_PID_H
#define ENCODERLESS_CONTROL_PID_H

#include <math.h>
#include <stdint.h>

#include "../core/angle.h"
#include "../core/numeric.h"

namespace encoderless {

/// Gains in "per second" form: output = kp*e + ki*integral(e dt) - kd*d(measurement)/dt.
/// For the yaw controller (error in deg, output in deg/s): kp in 1/s, ki in 1/s^2, kd in s*(1/s) = 1.
struct PidGains {
  float kp;
  float ki;
  float kd;
};

class Pid {
 public:
  constexpr Pid() {}
  /// Gains as above, output limit symmetric in output units (<= 0: unlimited).
  Pid(const PidGains& g, float outputLimit) {
    setGains(g);
    setOutputLimit(outputLimit);
  }

  /// Replace the gains; the integral term is kept, so the output does not jump. Non-finite or
  /// negative gains are refused (returns false, gains unchanged).
  bool setGains(const PidGains& g) {
    if (!gainOk(g.kp) || !gainOk(g.ki) || !gainOk(g.kd)) return false;
    gains_ = g;
    return true;
  }
  const PidGains& gains() const { return gains_; }

  /// |output| <= limit (output units). <= 0 or non-finite: no limit.
  void setOutputLimit(float limit) {
    outLimit_ = positiveOrInf(limit);
    if (!(flags_ & kOwnILimit)) iLimit_ = outLimit_;
  }
  float outputLimit() const { return isFiniteF(outLimit_) ? outLimit_ : 0.0f; }
  /// |integral term| <= limit (output units). <= 0 or non-finite: only the output limit bounds it.
  void setIntegralLimit(float limit) {
    // iLimit_ always holds the cap in force, so a step needs no choice between the two limits.
    const bool own = isPositiveFinite(limit);
    iLimit_ = own ? limit : outLimit_;
    flags_ = uint8_t(own ? flags_ | kOwnILimit : flags_ & ~kOwnILimit);
  }
  /// Time constant (s, resolution 1 ms, at most 0.255 s) of the derivative's low-pass; 0 turns it off.
  void setDerivativeFilter(float timeConstantS) {
    const float t = timeConstantS * 1e3f + 0.5f;
    dTauMs_ = t >= 1.0f ? (t < 255.0f ? uint8_t(t) : uint8_t(255u)) : uint8_t(0);  // NaN: off
    // Through a pointer set only here: a sketch that never filters carries no filter code.
    lowPass_ = dTauMs_ != 0 ? &Pid::lowPassD : nullptr;
  }

  /// Forget everything: integrator 0, no derivative history (the next update has no D term).
  void reset() {
    integral_ = dTerm_ = error_ = 0.0f;
    flags_ = uint8_t(flags_ & (kValid | kOwnILimit));
  }

  /// Reset so that the next update outputs `currentOutput` (the integrator absorbs the
  /// difference, capped): take over from another controller or from a manual command smoothly.
  void resetBumpless(float currentOutput) {
    reset();
    if (isFiniteF(currentOutput)) {
      flags_ = uint8_t(flags_ | kBumpless);
      integral_ = currentOutput;  // held here until the next step (output() reads it)
    }
  }

  /// One step: set point and measurement in the same unit, dtS > 0 seconds since the last update,
  /// outputSaturated = the output stage clamped the previous output. Returns the output (clamped
  /// to the limit). Non-finite input or negative dt: returns 0 and leaves the state untouched;
  /// dt = 0 returns the previous output.
  float update(float setpoint, float measurement, float dtS, bool outputSaturated = false) {
    // One test for both: the difference of two finite values is finite (short of overflow, which
    // is refused too), and any NaN or inf makes it NaN or inf.
    const float e = setpoint - measurement;
    if (!isFiniteF(e)) return reject();
    return step(e, measurement, measurement - last_, dtS, outputSaturated);
  }

  /// Heading mode (degrees): error = target - heading wrapped to (-180, 180]; the derivative uses
  /// the wrapped change of heading, so wrapped and continuous headings both work.
  float updateHeading(float targetDeg, float headingDeg, float dtS, bool outputSaturated = false) {
    const float e = targetDeg - headingDeg;  // finite exactly when both are (see update())
    if (!isFiniteF(e)) return reject();
    return step(wrapDeg180(e), headingDeg, angleDiffDeg(headingDeg, last_), dtS, outputSaturated);
  }

  /// The last output (clamped; 0 after reset(); after resetBumpless(x), x).
  float output() const { return limitOutput(pTerm() + dTerm_ + integral_); }
  /// Error of the last accepted update (set-point units).
  float error() const { return error_; }
  /// kp times the last error (with the current kp).
  ENCODERLESS_ALWAYS_INLINE float pTerm() const { return gains_.kp * error_; }
  float iTerm() const { return integral_; }
  float dTerm() const { return dTerm_; }
  /// The last output was clamped by the PID's own limit.
  bool limited() const { return (flags_ & kLimited) != 0; }
  /// False if the last call was refused (non-finite input or negative dt).
  bool lastInputValid() const { return (flags_ & kValid) != 0; }

 private:
  enum : uint8_t { kHaveLast = 1, kBumpless = 2, kLimited = 4, kValid = 8, kOwnILimit = 16 };

  ENCODERLESS_ALWAYS_INLINE static float positiveOrInf(float v) { return isPositiveFinite(v) ? v : INFINITY; }
  ENCODERLESS_ALWAYS_INLINE static bool gainOk(float v) { return bitsOf(v) < 0x7F800000UL || bitsOf(v) == 0x80000000UL; }  // >= 0 (or -0), finite

  // out clamped to the output limit; non-finite gives 0.
  float limitOutput(float out) const {
    if (magnitudeBits(out) > bitsOf(outLimit_)) out = __builtin_copysignf(outLimit_, out);
    return isFiniteF(out) ? out : 0.0f;
  }

  // First-order low-pass of the raw derivative term d over dtS.
  static float lowPassD(const Pid& p, float d, float dtS) {
    return p.dTerm_ + (d - p.dTerm_) * (dtS / (float(p.dTauMs_) * 1e-3f + dtS));
  }

  ENCODERLESS_ALWAYS_INLINE float reject() {
    flags_ = uint8_t(flags_ & ~kValid);
    return 0.0f;
  }

  // dMeas: change of the measurement since the last step (meaningless without history). The
  // limits are positive (or +inf), so every |x| > limit is an integer comparison of the bits.
  // One exit, and each input used as early as possible: fewer registers live, fewer spills.
  float step(float e, float measurement, float dMeas, float dtS, bool externalSat) {
    const uint32_t dtBits = bitsOf(dtS);
    uint8_t f = uint8_t(flags_ | kValid);
    float out;
    if ((dtBits << 1) == 0) {  // +-0: nothing elapsed
      out = output();
    } else if (dtBits >= 0x7F800000UL) {  // negative, inf or NaN
      f = uint8_t(f & ~kValid);
      out = 0.0f;
    } else {
      error_ = e;
      last_ = measurement;
      const float grow = gains_.ki * e * dtS;
      float pd = gains_.kp * e;
      // Derivative on measurement, zero on the first sample after a reset (and without kd: no division).
      float d = 0.0f;
      if ((f & kHaveLast) && magnitudeBits(gains_.kd) != 0) {
        d = -gains_.kd * dMeas / dtS;
        if (lowPass_ != nullptr) d = lowPass_(*this, d, dtS);
      }
      dTerm_ = d;
      pd += d;
      const uint32_t limitBits = bitsOf(outLimit_);

      float i = integral_;
      // pd + the integrator as it would grow: the output whenever it does grow uncapped (usual).
      float sum = 0.0f;
      bool sumIsOut = false;
      if (f & kBumpless) {
        i -= pd;  // integral_ holds the output to continue from
      } else {
        const float grown = i + grow;
        sum = pd + grown;
        // While saturated the integrator may move toward zero but never away from it.
        if (!((externalSat || magnitudeBits(sum) > limitBits) && magnitudeBits(grown) > magnitudeBits(i))) {
          i = grown;
          sumIsOut = true;
        }
      }
      if (magnitudeBits(i) > bitsOf(iLimit_)) {
        i = __builtin_copysignf(iLimit_, i);
        sumIsOut = false;
      }
      if (isFiniteF(i)) integral_ = i;
      else sumIsOut = false;

      f = uint8_t((f | kHaveLast) & ~(kBumpless | kLimited));
      out = sumIsOut ? sum : pd + integral_;
      if (magnitudeBits(out) > limitBits) f = uint8_t(f | kLimited);
      out = limitOutput(out);
    }
    flags_ = f;
    return out;
  }

  PidGains gains_ = {0.0f, 0.0f, 0.0f};
  float outLimit_ = INFINITY;
  float iLimit_ = INFINITY;  // the integral's cap: its own limit, or else the output limit
  float integral_ = 0.0f;
  float dTerm_ = 0.0f;
  float error_ = 0.0f;
  float last_ = 0.0f;
  float (*lowPass_)(const Pid&, float, float) = nullptr;  // derivative low-pass, or none
  uint8_t dTauMs_ = 0;  // its time constant, ms
  uint8_t flags_ = kValid;
};

}  // namespace encoderless

#endif  // ENCODERLESS_CONTROL_PID_H
