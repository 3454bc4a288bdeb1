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
  Status addPoint(bool backward, float commandRadS, float speedCmS) {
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
    const uint8_t last = uint8_t(count_[d] - 1);
    uint8_t i = 0;
    float x0 = 0.0f, y0 = 0.0f;
    for (; i < last && orderedLess(xs[i], ax); ++i) {
      x0 = xs[i];
      y0 = ys[i];
    }
    const float dx = xs[i] - x0;
    const float y = floatBits(dx) > 0 ? y0 + (ys[i] - y0) * (ax - x0) / dx : ys[i];
    return d ? -y : y;
  }

  // [forward|backward][i], command ascending (and so speed)
  float cmd_[2][kMaxPoints] = {};  ///< command, rad/s
  float spd_[2][kMaxPoints] = {};  ///< speed, cm/s
  uint8_t count_[2] = {0, 0};
};

}  // namespace encoderless

#endif  // ENCODERLESS_MOTION_SPEED_MODEL_H
