// PID controller with the time step passed in. Derivative on the measurement (a set-point step
// gives no kick) with an optional first-order low-pass; the integrator is kept in output units (a
// gain change does not bump the output), is capped, and may only shrink while the output is
// saturated, either by the PID's own limit or by the output stage (the mixer's yawSaturated).
// Heading mode wraps the error to (-180, 180] deg and differentiates the wrapped heading change.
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
    if (!isFiniteF(g.kp) || !isFiniteF(g.ki) || !isFiniteF(g.kd) || g.kp < 0.0f || g.ki < 0.0f || g.kd < 0.0f)
      return false;
    gains_ = g;
    return true;
  }
  const PidGains& gains() const { return gains_; }

  /// |output| <= limit (output units). <= 0 or non-finite: no limit.
  void setOutputLimit(float limit) { outLimit_ = isFiniteF(limit) && limit > 0.0f ? limit : 0.0f; }
  float outputLimit() const { return outLimit_; }
  /// |integral term| <= limit (output units). <= 0 or non-finite: only the output limit bounds it.
  void setIntegralLimit(float limit) { iLimit_ = isFiniteF(limit) && limit > 0.0f ? limit : 0.0f; }
  /// Time constant (s) of the derivative's low-pass; 0 turns it off.
  void setDerivativeFilter(float timeConstantS) { dTau_ = isFiniteF(timeConstantS) && timeConstantS > 0.0f ? timeConstantS : 0.0f; }

  /// Forget everything: integrator 0, no derivative history (the next update has no D term).
  void reset() {
    integral_ = 0.0f;
    dTerm_ = 0.0f;
    pTerm_ = 0.0f;
    output_ = 0.0f;
    haveLast_ = false;
    bumpless_ = false;
  }

  /// Reset so that the next update outputs `currentOutput` (the integrator absorbs the
  /// difference, capped): take over from another controller or from a manual command smoothly.
  void resetBumpless(float currentOutput) {
    reset();
    if (isFiniteF(currentOutput)) {
      bumpless_ = true;
      heldOutput_ = currentOutput;
      output_ = currentOutput;
    }
  }

  /// One step: set point and measurement in the same unit, dtS > 0 seconds since the last update,
  /// outputSaturated = the output stage clamped the previous output. Returns the output (clamped
  /// to the limit). Non-finite input or negative dt: returns 0 and leaves the state untouched;
  /// dt = 0 returns the previous output.
  float update(float setpoint, float measurement, float dtS, bool outputSaturated = false) {
    if (!isFiniteF(setpoint) || !isFiniteF(measurement)) return reject();
    const float dMeas = haveLast_ ? measurement - last_ : 0.0f;
    return step(setpoint - measurement, measurement, dMeas, dtS, outputSaturated);
  }

  /// Heading mode (degrees): error = target - heading wrapped to (-180, 180]; the derivative uses
  /// the wrapped change of heading, so wrapped and continuous headings both work.
  float updateHeading(float targetDeg, float headingDeg, float dtS, bool outputSaturated = false) {
    if (!isFiniteF(targetDeg) || !isFiniteF(headingDeg)) return reject();
    const float dMeas = haveLast_ ? angleDiffDeg(headingDeg, last_) : 0.0f;
    return step(angleDiffDeg(targetDeg, headingDeg), headingDeg, dMeas, dtS, outputSaturated);
  }

  float output() const { return output_; }
  /// Error of the last accepted update (set-point units).
  float error() const { return error_; }
  float pTerm() const { return pTerm_; }
  float iTerm() const { return integral_; }
  float dTerm() const { return dTerm_; }
  /// The last output was clamped by the PID's own limit.
  bool limited() const { return limited_; }
  /// False if the last call was refused (non-finite input or negative dt).
  bool lastInputValid() const { return valid_; }

 private:
  float reject() {
    valid_ = false;
    return 0.0f;
  }

  float step(float e, float measurement, float dMeas, float dtS, bool externalSat) {
    if (!isFiniteF(dtS) || dtS < 0.0f) return reject();
    valid_ = true;
    if (dtS == 0.0f) return output_;
    error_ = e;
    pTerm_ = gains_.kp * e;

    // Derivative on measurement, zero on the first sample after a reset.
    float dRaw = haveLast_ ? -gains_.kd * dMeas / dtS : 0.0f;
    if (dTau_ > 0.0f && haveLast_) dTerm_ += (dRaw - dTerm_) * (dtS / (dTau_ + dtS));
    else dTerm_ = dRaw;
    last_ = measurement;
    haveLast_ = true;

    float i = integral_;
    if (bumpless_) {
      i = heldOutput_ - pTerm_ - dTerm_;
      bumpless_ = false;
    } else {
      const float grown = i + gains_.ki * e * dtS;
      const bool ownSat = outLimit_ > 0.0f && absOf(pTerm_ + grown + dTerm_) > outLimit_;
      // While saturated the integrator may move toward zero but never away from it.
      if (!((externalSat || ownSat) && absOf(grown) > absOf(i))) i = grown;
    }
    const float cap = iLimit_ > 0.0f ? iLimit_ : outLimit_;
    if (cap > 0.0f) i = clamp(i, -cap, cap);
    if (isFiniteF(i)) integral_ = i;

    float out = pTerm_ + integral_ + dTerm_;
    limited_ = false;
    if (outLimit_ > 0.0f && absOf(out) > outLimit_) {
      out = out > 0.0f ? outLimit_ : -outLimit_;
      limited_ = true;
    }
    output_ = isFiniteF(out) ? out : 0.0f;
    return output_;
  }

  PidGains gains_ = {0.0f, 0.0f, 0.0f};
  float outLimit_ = 0.0f;
  float iLimit_ = 0.0f;
  float dTau_ = 0.0f;
  float integral_ = 0.0f;
  float pTerm_ = 0.0f;
  float dTerm_ = 0.0f;
  float error_ = 0.0f;
  float output_ = 0.0f;
  float last_ = 0.0f;
  float heldOutput_ = 0.0f;
  bool haveLast_ = false;
  bool bumpless_ = false;
  bool limited_ = false;
  bool valid_ = true;
};

}  // namespace encoderless

#endif  // ENCODERLESS_CONTROL_PID_H
