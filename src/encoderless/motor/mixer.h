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
// (An invalid map's limits are 0, so the results are 0 without a validity test.)
inline float maxYawRateDps(const ServoMap& left, const ServoMap& right) {
  const float pos = minOf(left.maxPositiveRadS(), right.maxPositiveRadS());
  const float neg = minOf(-left.maxNegativeRadS(), -right.maxNegativeRadS());
  return radToDeg(2.0f * minOf(pos, neg));
}

/// Largest forward wheel-rate command (rad/s, > 0) both wheels deliver with no turning; 0 if a map
/// is invalid. Going backward the limit can differ: pass backward = true.
inline float maxForwardRadS(const ServoMap& left, const ServoMap& right, bool backward = false) {
  // forward: left needs omegaL = -c, right omegaR = +c
  return backward ? minOf(left.maxPositiveRadS(), -right.maxNegativeRadS())
                  : minOf(-left.maxNegativeRadS(), right.maxPositiveRadS());
}

namespace detail {
// mixRates() into m, which the Mixer keeps: no copy of the result (22 bytes) per control step.
inline void mixInto(MixResult& m, const ServoMap& left, const ServoMap& right, float forwardRadS, float yawRateDps) {
  m = MixResult{0.0f, 0.0f, 0.0f, 0.0f, 1.0f, false, false, false};
  if (!left.valid() || !right.valid()) return;
  m.valid = true;
  const float c = isFiniteF(forwardRadS) ? forwardRadS : 0.0f;
  const float lp = left.maxPositiveRadS(), ln = left.maxNegativeRadS();
  const float rp = right.maxPositiveRadS(), rn = right.maxNegativeRadS();

  // Each wheel's share of the yaw rate, clamped to what both wheels can give that way round (the
  // smaller magnitude of the two limits): one integer comparison of magnitudes. Unclamped, the
  // rate delivered is the rate asked for, with no round trip through rad/s.
  if (!isFiniteF(yawRateDps)) yawRateDps = 0.0f;
  float y = (0.5f * kRadPerDeg) * yawRateDps;
  const float limit = __builtin_signbitf(y) ? orderedMin(-ln, -rn) : orderedMin(lp, rp);
  m.yawRateDps = yawRateDps;
  if (orderedLess(limit, absOf(y))) {
    y = __builtin_copysignf(limit, y);
    m.yawSaturated = true;
    m.yawRateDps = (2.0f * kDegPerRad) * y;
  }

  // The largest share s of the forward command c that still fits, left = y - s*c and right =
  // y + s*c: the wheel that c drives down keeps above its low limit, the other below its high one.
  // One division, and only when the command is cut.
  const float a = absOf(c);
  float f = c;
  // Below half the smallest of the four limits, |y| and |c| both leave room: the room, rounded, is
  // at least that half (a power of two apart from the limit, so representable), never below a.
  // So the usual step decides it on the bits alone (limits of valid maps are normal floats).
  const uint32_t lo = minOf(minOf(bitsOf(lp), magnitudeBits(ln)), minOf(bitsOf(rp), magnitudeBits(rn)));
  const uint32_t half = lo - 0x00800000UL;
  if (magnitudeBits(y) >= half || magnitudeBits(c) >= half) {
    // (Magnitudes: compared as integers, see orderedLess in core/numeric.h.)
    const float room = floatBits(c) > 0 ? orderedMin(y - ln, rp - y) : orderedMin(lp - y, y - rn);
    if (orderedLess(room, a)) {
      m.speedScale = orderedMax(room, 0.0f) / a;  // room < 0 cannot happen with y inside; guards rounding
      m.speedScaled = true;
      f = m.speedScale * c;
    }
  }
  m.forwardRadS = f;
  m.leftRadS = y - f;
  m.rightRadS = y + f;
}
}  // namespace detail

/// Mix a forward wheel-rate command (rad/s, the thesis's per-wheel command; positive = forward)
/// and a yaw rate (deg/s, CCW positive) into the two contributions, heading first. Non-finite
/// inputs count as 0. Pure function: blocks on nothing, writes nothing.
inline MixResult mixRates(const ServoMap& left, const ServoMap& right, float forwardRadS, float yawRateDps) {
  MixResult m;
  detail::mixInto(m, left, right, forwardRadS, yawRateDps);
  return m;
}

/// Drives two servos (any types modelling the ServoOutput seam, see core/seams.h) from robot
/// commands through their maps. A contribution of (nearly) zero stops that servo's pulses.
template <class LeftServo, class RightServo>
class Mixer {
 public:
  // last_ is what mixRates() gives for the default (invalid) maps, as a constant.
  constexpr Mixer(LeftServo& left, RightServo& right)
      : left_(left), right_(right), last_{0.0f, 0.0f, 0.0f, 0.0f, 1.0f, false, false, false}, maxYawDps_(0.0f) {}

  /// Install the learned maps; until both are valid, drive() only stops the servos.
  void setMaps(const ServoMap& left, const ServoMap& right) {
    lmap_ = left;
    rmap_ = right;
    maxYawDps_ = encoderless::maxYawRateDps(lmap_, rmap_);
  }
  const ServoMap& leftMap() const { return lmap_; }
  LeftServo& leftServo() { return left_; }
  RightServo& rightServo() { return right_; }
  const ServoMap& rightMap() const { return rmap_; }
  /// See the free function: the heading PID's output limit (deg/s). Kept by setMaps(): the
  /// planner asks at every segment start, and it takes four comparisons and two multiplies.
  float maxYawRateDps() const { return maxYawDps_; }

  /// Command forward wheel rate (rad/s, positive = forward) and yaw rate (deg/s, CCW positive);
  /// writes both servos at once and returns what was commanded. Blocks on nothing.
  MixResult drive(float forwardRadS, float yawRateDps) {
    detail::mixInto(last_, lmap_, rmap_, forwardRadS, yawRateDps);
    write();
    return last_;
  }

  /// Drive one wheel alone (the thesis's response-curve experiment): omega in rad/s of robot yaw;
  /// the other servo is stopped. Returns whether the request was clamped.
  /// (last() then shows that wheel's omega as its contribution.)
  bool driveSingle(bool leftWheel, float omegaRadS) {
    last_ = mixRates(lmap_, rmap_, 0, 0);
    (leftWheel ? last_.leftRadS : last_.rightRadS) = omegaRadS;
    write();
    return (leftWheel ? leftCommand() : rightCommand()).saturated;
  }

  /// Stop both servos' pulses.
  void stop() { drive(0.0f, 0.0f); }

  const MixResult& last() const { return last_; }
  /// The last command sent to each servo (pulse, stop, clamped), from last()'s contributions.
  ServoCommand leftCommand() const { return lmap_.toPulse(last_.leftRadS); }
  ServoCommand rightCommand() const { return rmap_.toPulse(last_.rightRadS); }

 private:
  void write() {
    apply(left_, leftCommand());
    apply(right_, rightCommand());
  }
  template <class S>
  static void apply(S& servo, const ServoCommand& c) {
    if (c.stop) servo.stop();
    else servo.writeMicroseconds(c.pulseUs);
  }

  // The result and the limit first: on AVR members within 64 bytes of `this` are one instruction
  // away, and the maps are reached through their own addresses anyway.
  LeftServo& left_;
  RightServo& right_;
  MixResult last_;
  float maxYawDps_;
  ServoMap lmap_;
  ServoMap rmap_;
};

}  // namespace encoderless

#endif  // ENCODERLESS_MOTOR_MIXER_H
