// The learned map of one continuous-rotation servo: a rotation-rate contribution omega (rad/s of
// robot yaw when only this wheel turns, CCW positive) to a pulse width. Per direction it is the
// thesis's straight line from the dead-zone edge to the top of the linear region; beyond the top a
// request is clamped and flagged, never extrapolated. Which side of the dead band turns the robot
// CCW is learned (the sign), so wiring and mounting do not matter.
#ifndef ENCODERLESS_MOTOR_SERVO_MAP_H
#define ENCODERLESS_MOTOR_SERVO_MAP_H

#include <math.h>
#include <stdint.h>

#include "../core/numeric.h"
#include "../core/status.h"

namespace encoderless {

/// Requests smaller than this (rad/s) mean "stand still" (the thesis used the same 0.001 rad/s).
constexpr float kServoStopRateRadS = 0.001f;

/// One direction of one servo: omega = topRateRadS * (pulse - zeroPulseUs) / (topPulseUs - zeroPulseUs)
/// for pulses between zeroPulseUs (where the line meets omega = 0, the dead-zone edge) and
/// topPulseUs (top of the linear region). Plain data, so a calibration record can store it.
struct ServoDirection {
  float zeroPulseUs;  ///< pulse where the fitted line crosses omega = 0 (µs)
  float topPulseUs;   ///< top of the linear region (µs)
  float topRateRadS;  ///< omega at topPulseUs (rad/s, signed; its sign names the direction)

  /// True when the line is usable: distinct pulses, a non-zero finite top rate.
  bool valid() const {
    // Magnitudes compared as integers (a NaN passes them, but makes the product NaN); an infinity
    // makes the product infinite.
    const float span = topPulseUs - zeroPulseUs;
    return magnitudeBits(span) >= bitsOf(1.0f) && magnitudeBits(topRateRadS) > bitsOf(kServoStopRateRadS) &&
           isFiniteF(span * topRateRadS);
  }
  /// Rate change per µs of pulse along the line (rad/s per µs, signed).
  float slopeRadSPerUs() const { return topRateRadS / (topPulseUs - zeroPulseUs); }
};

/// What a servo should do for a requested omega.
struct ServoCommand {
  uint16_t pulseUs;  ///< pulse to write (the stop pulse when stop is true)
  bool stop;         ///< omega was (nearly) zero: the caller may send no pulses at all
  bool saturated;    ///< omega was beyond the linear region and was clamped to its top
};

class ServoMap {
 public:
  /// An empty (invalid) map; toPulse() then always says stop.
  constexpr ServoMap()
      : positive_{0, 0, 0}, negative_{0, 0, 0}, usPerRadS_{0.0f, 0.0f}, roundedZeroUs_{0.0f, 0.0f}, stopPulseUs_(1500) {}

  /// Build from the two directions (positive: the one whose topRateRadS > 0). The stop pulse is
  /// the middle of the dead band between the two zero pulses. Returns InvalidArgument (and leaves
  /// the map unchanged) if a line is unusable, the signs are not one positive and one negative, or
  /// the two lines do not lie on opposite sides of a dead band.
  Status set(const ServoDirection& positive, const ServoDirection& negative) {
    // Each line must rise away from the dead band (spans of opposite signs), and the bands' outer
    // sides must face away from each other: the positive line's zero lies on its own side.
    // (Valid lines have finite spans of 1 µs or more and finite non-zero rates, and pulses are
    // far from 0, so the sign tests are bit tests: sp * sn < 0 is a sign difference, and
    // (zero+ - zero-) * sp >= 0 a difference of 0 or one of sp's sign.)
    const float sp = positive.topPulseUs - positive.zeroPulseUs;
    const float sn = negative.topPulseUs - negative.zeroPulseUs;
    const float gap = positive.zeroPulseUs - negative.zeroPulseUs;
    if (!positive.valid() || !negative.valid() || __builtin_signbitf(positive.topRateRadS) ||
        !__builtin_signbitf(negative.topRateRadS) || __builtin_signbitf(sp) == __builtin_signbitf(sn) ||
        (magnitudeBits(gap) != 0 && __builtin_signbitf(gap) != __builtin_signbitf(sp)))
      return Status::InvalidArgument;
    positive_ = positive;
    negative_ = negative;
    usPerRadS_[0] = sp / positive.topRateRadS;
    usPerRadS_[1] = sn / negative.topRateRadS;
    roundedZeroUs_[0] = positive.zeroPulseUs + 0.5f;
    roundedZeroUs_[1] = negative.zeroPulseUs + 0.5f;
    stopPulseUs_ = uint16_t(0.5f * (positive.zeroPulseUs + negative.zeroPulseUs) + 0.5f);
    return Status::Ok;
  }

  /// The thesis's fit for one direction: the line through the dead-zone edge (first pulse that
  /// moved, and the rate seen there) and the top point (e.g. 1300 or 1650 µs and its rate). Rates
  /// in rad/s, same sign, |topRate| > |edgeRate|. On bad points the result is not valid().
  static ServoDirection lineThrough(float edgePulseUs, float edgeRateRadS, float topPulseUs, float topRateRadS) {
    ServoDirection d = {0.0f, 0.0f, 0.0f};
    const float dr = topRateRadS - edgeRateRadS, dp = topPulseUs - edgePulseUs;
    // Same sign, and the top further from 0 than the edge: top * (top - edge) > 0.
    if (!(edgeRateRadS * topRateRadS >= 0.0f) || !(topRateRadS * dr > 0.0f) || !(absOf(dp) >= 1.0f)) return d;
    d.zeroPulseUs = edgePulseUs - edgeRateRadS * dp / dr;
    d.topPulseUs = topPulseUs;
    d.topRateRadS = topRateRadS;
    return d;
  }

  /// set() is the only way in, and it stores a positive top rate only with two usable lines (an
  /// empty map holds zeros), so one sign test says it.
  bool valid() const { return floatBits(positive_.topRateRadS) > 0; }
  const ServoDirection& positive() const { return positive_; }
  const ServoDirection& negative() const { return negative_; }
  /// Middle of the dead band (µs): what to write when pulses must keep going but the wheel must not turn.
  uint16_t stopPulseUs() const { return stopPulseUs_; }
  /// Largest omega this servo delivers inside the linear region (rad/s, > 0; 0 if invalid).
  float maxPositiveRadS() const { return positive_.topRateRadS; }
  /// Most negative omega inside the linear region (rad/s, < 0; 0 if invalid).
  float maxNegativeRadS() const { return negative_.topRateRadS; }
  /// +1 if pulses above the dead band turn the robot CCW, -1 if pulses below do (0 if invalid).
  int8_t sign() const {
    return valid() ? int8_t(positive_.topPulseUs > positive_.zeroPulseUs ? 1 : -1) : int8_t(0);
  }

  /// Pulse for omega (rad/s). |omega| < kServoStopRateRadS (or NaN, or an invalid map) gives stop;
  /// beyond the linear region the pulse is the top of the region and saturated is set.
  ServoCommand toPulse(float omegaRadS) const {
    ServoCommand c = {stopPulseUs_, true, false};
    if (!valid() || !isFiniteF(omegaRadS) || orderedLess(absOf(omegaRadS), kServoStopRateRadS)) return c;
    const uint8_t i = floatBits(omegaRadS) > 0 ? 0 : 1;
    const ServoDirection& d = i == 0 ? positive_ : negative_;
    if (orderedLess(absOf(d.topRateRadS), absOf(omegaRadS))) {
      omegaRadS = d.topRateRadS;
      c.saturated = true;
    }
    c.pulseUs = uint16_t(roundedZeroUs_[i] + omegaRadS * usPerRadS_[i]);  // pulses are > 0
    c.stop = false;
    return c;
  }

  /// The model's omega for a pulse (rad/s): 0 inside the dead band, the line up to the top of the
  /// linear region, and the top rate past it (the model knows nothing beyond; *saturated set).
  float rateAt(float pulseUs, bool* saturated = nullptr) const {
    if (saturated) *saturated = false;
    if (!valid()) return 0.0f;
    const ServoDirection* ds[2] = {&positive_, &negative_};
    for (uint8_t i = 0; i < 2; ++i) {
      const ServoDirection& d = *ds[i];
      const float span = d.topPulseUs - d.zeroPulseUs;
      const float f = (pulseUs - d.zeroPulseUs) / span;
      if (f <= 0.0f) continue;
      if (f > 1.0f) {
        if (saturated) *saturated = true;
        return d.topRateRadS;
      }
      return f * d.topRateRadS;
    }
    return 0.0f;
  }

 private:
  ServoDirection positive_;
  ServoDirection negative_;
  // µs of pulse per rad/s along each line ([0] positive, [1] negative), kept by set(): toPulse()
  // runs twice every control step, and a multiply there is ~450 cycles cheaper than a division.
  float usPerRadS_[2];
  // Each line's zero pulse plus the half µs that rounds (one addition less per toPulse()).
  float roundedZeroUs_[2];
  uint16_t stopPulseUs_;
};

}  // namespace encoderless

#endif  // ENCODERLESS_MOTOR_SERVO_MAP_H
