// Linear speed model: the per-wheel rotation-rate command (rad/s, the thesis's c) against the real
// robot speed (cm/s), forward and backward separately, as a piecewise-linear curve through the
// measured points and the origin. The thesis used one gain and saw the curve bend above about
// 1 rad/s; interpolating between two or more measured speeds keeps that bend.
#ifndef ENCODERLESS_MOTION_SPEED_MODEL_H
#define ENCODERLESS_MOTION_SPEED_MODEL_H

#include <stdint.h>

#include "../core/numeric.h"
#include "../core/status.h"

namespace encoderless {

class SpeedModel {
 public:
  static const uint8_t kMaxPoints = 6;

  /// Forget all points of both directions.
  void clear() { count_[0] = count_[1] = 0; }

  /// Add a measured point: command magnitude (rad/s, > 0) gives speed magnitude (cm/s, > 0) going
  /// forward (backward = false) or backward. Points are kept sorted by command. Returns
  /// InvalidArgument for non-positive or non-finite values, QueueFull when kMaxPoints are held.
  /// (Out of line on AVR: a calibration adds a dozen points, each a copy of this otherwise.)
  ENCODERLESS_AVR_NOINLINE Status addPoint(bool backward, float commandRadS, float speedCmS) {
    if (!isPositiveFinite(commandRadS) || !isPositiveFinite(speedCmS)) return Status::InvalidArgument;
    const uint8_t d = backward ? 1 : 0;
    if (count_[d] >= kMaxPoints) return Status::QueueFull;
    float* const first = cmd_[d];
    float* c = first + count_[d];  // insertion sort from the end
    float* v = spd_[d] + count_[d];
    ++count_[d];
    for (; c != first && orderedLess(commandRadS, c[-1]); --c, --v) {
      *c = c[-1];
      *v = v[-1];
    }
    *c = commandRadS;
    *v = speedCmS;
    // Each segment's slope both ways (the one ending at point i, from the origin for i = 0): a
    // lookup, at every control step that changes speed, then multiplies instead of dividing.
    // 0 marks a segment that answers its end point (no length that way, or no rise).
    float x0 = 0.0f, y0 = 0.0f;
    const float* y = spd_[d];
    float* k = slope_[d];
    float* q = inverse_[d];
    for (const float* x = first; x != first + count_[d]; ++x, ++y, ++k, ++q) {
      const float dx = *x - x0, dy = *y - y0;
      *k = floatBits(dx) > 0 ? dy / dx : 0.0f;  // (speeds need not rise: may be < 0)
      *q = floatBits(dy) > 0 ? dx / dy : 0.0f;
      x0 = *x;
      y0 = *y;
    }
    return Status::Ok;
  }

  /// An ideal model for a robot whose wheel speed is commandRadS * separationCm in both directions
  /// (a wheel's yaw contribution is its rim speed over the wheel separation).
  static SpeedModel ideal(float wheelSeparationCm) {
    SpeedModel m;
    m.addPoint(false, 1.0f, wheelSeparationCm);
    m.addPoint(true, 1.0f, wheelSeparationCm);
    return m;
  }

  /// Both directions have at least one point.
  bool valid() const { return count_[0] > 0 && count_[1] > 0; }
  uint8_t pointCount(bool backward) const { return count_[backward ? 1 : 0]; }

  /// Signed speed (cm/s, positive = forward) for a signed command (rad/s). Beyond the last point
  /// the last segment's slope continues (the mixer limits the command anyway). 0 when invalid.
  float speedCmS(float commandRadS) const { return lookup(commandRadS, false); }

  /// Signed command (rad/s) that gives the signed speed (cm/s); the inverse of speedCmS().
  float commandRadS(float speedCmS) const { return lookup(speedCmS, true); }

  /// True when both commands (rad/s, signed) lie on one rising segment of one direction's
  /// polyline, where the speed is linear in the command: the mean of their speeds is then the
  /// speed at their mean command. Integer compares only. False when invalid.
  ENCODERLESS_AVR_NOINLINE bool sameSegment(float a, float b) const {
    const uint8_t d = __builtin_signbitf(a) ? 1 : 0;
    if (!valid() || bitsOf(a) >> 31 != bitsOf(b) >> 31) return false;
    const uint8_t i = segment(cmd_[d], count_[d], absOf(a));
    // Only a rising segment (a slope of 0 also marks one of no length, where lookup() answers a
    // constant): where the speeds rise, as calibrated ones do, commandRadS() inverts speedCmS().
    return i == segment(cmd_[d], count_[d], absOf(b)) && floatBits(slope_[d][i]) > 0;
  }

  /// Point i (0..pointCount-1) of a direction, for reports and storage.
  float pointCommandRadS(bool backward, uint8_t i) const { return cmd_[backward ? 1 : 0][i]; }
  float pointSpeedCmS(bool backward, uint8_t i) const { return spd_[backward ? 1 : 0][i]; }

 private:
  // y(x) on the polyline (0,0), (x0,y0), ... of the direction of x's sign, x's points ascending,
  // extended past the end; inverse swaps the axes (both are ascending).
  float lookup(float x, bool inverse) const {
    if (!valid() || !isFiniteF(x)) return 0.0f;
    const uint8_t d = __builtin_signbitf(x) ? 1 : 0;
    const float* xs = inverse ? spd_[d] : cmd_[d];
    const float* ys = inverse ? cmd_[d] : spd_[d];
    const float ax = absOf(x);
    if (floatBits(ax) == 0) return 0.0f;  // standing still (every turn): no division
    const uint8_t i = segment(xs, count_[d], ax);
    const float k = (inverse ? inverse_ : slope_)[d][i];
    float y = ys[i];
    if (magnitudeBits(k) != 0) y = i == 0 ? k * ax : ys[i - 1] + k * (ax - xs[i - 1]);
    return d ? -y : y;
  }

  // The segment of the n >= 1 ascending points xs that holds ax >= 0: the one ending at the
  // first point not below it, or the last.
  ENCODERLESS_AVR_NOINLINE static uint8_t segment(const float* xs, uint8_t n, float ax) {
    const uint8_t last = uint8_t(n - 1);
    uint8_t i = 0;
    while (i < last && orderedLess(xs[i], ax)) ++i;
    return i;
  }

  // [forward|backward][i], command ascending (and so speed)
  float cmd_[2][kMaxPoints] = {};  ///< command, rad/s
  float spd_[2][kMaxPoints] = {};  ///< speed, cm/s
  float slope_[2][kMaxPoints] = {};    ///< speed per command of the segment ending at point i
  float inverse_[2][kMaxPoints] = {};  ///< command per speed of the same segment
  uint8_t count_[2] = {0, 0};
};

}  // namespace encoderless

#endif  // ENCODERLESS_MOTION_SPEED_MODEL_H
