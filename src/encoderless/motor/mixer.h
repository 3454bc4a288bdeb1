// The two-motor mixer: a robot command (forward wheel rate, yaw rate) becomes the two wheels'
// rotation-rate contributions and then their pulses. The thesis measured that the contributions
// add: omega = omegaL + omegaR. A wheel rolling forward turns the robot about the other wheel, the
// left one clockwise (omega < 0) and the right one counter-clockwise, so a forward command c gives
// omegaL = yaw/2 - c and omegaR = yaw/2 + c (the thesis firmware's servo1 = v + c, servo2 = v - c
// with its clockwise-positive yaw). When the pair cannot deliver both, the heading wins: the yaw
// rate is clamped only to what both wheels can give, and the forward part is scaled back.
#ifndef ENCODERLESS_MOTOR_MIXER_H
#define ENCODERLESS_MOTOR_MIXER_H

#include <stdint.h>

#include "../core/angle.h"
#include "../core/numeric.h"
#include "servo_map.h"

namespace encoderless {

/// What the mixer commanded. yawSaturated is what a heading PID should take as "output saturated".
struct MixResult {
  float leftRadS;     ///< left wheel's contribution to the robot's yaw rate, rad/s
  float rightRadS;    ///< right wheel's contribution, rad/s
  float forwardRadS;  ///< forward wheel-rate command kept after scaling, rad/s
  float yawRateDps;   ///< robot yaw rate commanded after clamping, deg/s (CCW positive)
  float speedScale;   ///< forwardRadS / requested forward rate, 0..1 (1 when nothing was cut)
  bool yawSaturated;  ///< the yaw rate itself was beyond the wheels' linear regions and was clamped
  bool speedScaled;   ///< the forward part was reduced so the yaw rate could be delivered
  bool valid;         ///< both maps were valid (otherwise everything is 0 and the wheels stop)
  bool saturated() const { return yawSaturated || speedScaled; }
};

/// Largest yaw rate (deg/s, > 0) both directions of both maps deliver with no forward motion:
/// each wheel gives half. 0 if a map is invalid. Use it as the heading PID's output limit.
inline float maxYawRateDps(const ServoMap& left, const ServoMap& right) {
  if (!left.valid() || !right.valid()) return 0.0f;
  const float pos = minOf(left.maxPositiveRadS(), right.maxPositiveRadS());
  const float neg = minOf(-left.maxNegativeRadS(), -right.maxNegativeRadS());
  return radToDeg(2.0f * minOf(pos, neg));
}

/// Largest forward wheel-rate command (rad/s, > 0) both wheels deliver with no turning; 0 if a map
/// is invalid. Going backward the limit can differ: pass backward = true.
inline float maxForwardRadS(const ServoMap& left, const ServoMap& right, bool backward = false) {
  if (!left.valid() || !right.valid()) return 0.0f;
  // forward: left needs omegaL = -c, right omegaR = +c
  return backward ? minOf(left.maxPositiveRadS(), -right.maxNegativeRadS())
                  : minOf(-left.maxNegativeRadS(), right.maxPositiveRadS());
}

/// Mix a forward wheel-rate command (rad/s, the thesis's per-wheel command; positive = forward)
/// and a yaw rate (deg/s, CCW positive) into the two contributions, heading first. Non-finite
/// inputs count as 0. Pure function: blocks on nothing, writes nothing.
inline MixResult mixRates(const ServoMap& left, const ServoMap& right, float forwardRadS, float yawRateDps) {
  MixResult m = {0.0f, 0.0f, 0.0f, 0.0f, 1.0f, false, false, false};
  if (!left.valid() || !right.valid()) return m;
  m.valid = true;
  if (!isFiniteF(forwardRadS)) forwardRadS = 0.0f;
  if (!isFiniteF(yawRateDps)) yawRateDps = 0.0f;
  const float lp = left.maxPositiveRadS(), ln = left.maxNegativeRadS();
  const float rp = right.maxPositiveRadS(), rn = right.maxNegativeRadS();

  // Each wheel's share of the yaw rate, clamped to what both wheels can give.
  float y = 0.5f * degToRad(yawRateDps);
  const float yHi = minOf(lp, rp), yLo = maxOf(ln, rn);
  if (y > yHi) {
    y = yHi;
    m.yawSaturated = true;
  } else if (y < yLo) {
    y = yLo;
    m.yawSaturated = true;
  }

  // The largest share s of the forward command that still fits: left = y - s*c, right = y + s*c.
  const float c = forwardRadS;
  float s = 1.0f;
  if (c > 0.0f) {
    s = minOf(s, minOf((y - ln) / c, (rp - y) / c));
  } else if (c < 0.0f) {
    s = minOf(s, minOf((lp - y) / -c, (y - rn) / -c));
  }
  if (s < 0.0f) s = 0.0f;  // cannot happen with y inside the limits; guards rounding
  if (s < 1.0f) m.speedScaled = true;

  m.speedScale = s;
  m.forwardRadS = s * c;
  m.yawRateDps = radToDeg(2.0f * y);
  m.leftRadS = y - m.forwardRadS;
  m.rightRadS = y + m.forwardRadS;
  return m;
}

/// Drives two servos (any types modelling the ServoOutput seam, see core/seams.h) from robot
/// commands through their maps. A contribution of (nearly) zero stops that servo's pulses.
template <class LeftServo, class RightServo>
class Mixer {
 public:
  // last_ is what mixRates() gives for the default (invalid) maps, as a constant.
  constexpr Mixer(LeftServo& left, RightServo& right)
      : left_(left), right_(right), last_{0.0f, 0.0f, 0.0f, 0.0f, 1.0f, false, false, false} {}

  /// Install the learned maps; until both are valid, drive() only stops the servos.
  void setMaps(const ServoMap& left, const ServoMap& right) {
    lmap_ = left;
    rmap_ = right;
  }
  const ServoMap& leftMap() const { return lmap_; }
  const ServoMap& rightMap() const { return rmap_; }
  /// See the free function: the heading PID's output limit (deg/s).
  float maxYawRateDps() const { return encoderless::maxYawRateDps(lmap_, rmap_); }

  /// Command forward wheel rate (rad/s, positive = forward) and yaw rate (deg/s, CCW positive);
  /// writes both servos at once and returns what was commanded. Blocks on nothing.
  MixResult drive(float forwardRadS, float yawRateDps) {
    last_ = mixRates(lmap_, rmap_, forwardRadS, yawRateDps);
    apply(left_, lmap_, last_.leftRadS, leftCmd_);
    apply(right_, rmap_, last_.rightRadS, rightCmd_);
    return last_;
  }

  /// Drive one wheel alone (the thesis's response-curve experiment): omega in rad/s of robot yaw;
  /// the other servo is stopped. Returns whether the request was clamped.
  bool driveSingle(bool leftWheel, float omegaRadS) {
    last_ = mixRates(lmap_, rmap_, 0, 0);
    if (leftWheel) {
      apply(left_, lmap_, omegaRadS, leftCmd_);
      apply(right_, rmap_, 0.0f, rightCmd_);
      return leftCmd_.saturated;
    }
    apply(left_, lmap_, 0.0f, leftCmd_);
    apply(right_, rmap_, omegaRadS, rightCmd_);
    return rightCmd_.saturated;
  }

  /// Stop both servos' pulses.
  void stop() { drive(0.0f, 0.0f); }

  const MixResult& last() const { return last_; }
  /// The last command sent to each servo (pulse, stop, clamped).
  const ServoCommand& leftCommand() const { return leftCmd_; }
  const ServoCommand& rightCommand() const { return rightCmd_; }

 private:
  template <class S>
  static void apply(S& servo, const ServoMap& map, float omega, ServoCommand& out) {
    out = map.toPulse(omega);
    if (out.stop) servo.stop();
    else servo.writeMicroseconds(out.pulseUs);
  }

  LeftServo& left_;
  RightServo& right_;
  ServoMap lmap_;
  ServoMap rmap_;
  MixResult last_;
  ServoCommand leftCmd_ = {1500, true, false};
  ServoCommand rightCmd_ = {1500, true, false};
};

}  // namespace encoderless

#endif  // ENCODERLESS_MOTOR_MIXER_H
