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
  static const uint8_t kMaxPoints = 4;

  /// Forget all points of both directions.
  void clear() { count_[0] = count_[1] = 0; }

  /// Add a measured point: command magnitude (rad/s, > 0) gives speed magnitude (cm/s, > 0) going
  /// forward (backward = false) or backward. Points are kept sorted by command. Returns
  /// InvalidArgument for non-positive or non-finite values, QueueFull when kMaxPoints are held.
  Status addPoint(bool backward, float commandRadS, float speedCmS) {
    if (!isFiniteF(commandRadS) || !isFiniteF(speedCmS) || commandRadS <= 0.0f || speedCmS <= 0.0f)
      return Status::InvalidArgument;
    const uint8_t d = backward ? 1 : 0;
    if (count_[d] >= kMaxPoints) return Status::QueueFull;
    uint8_t i = count_[d];
    while (i > 0 && cmd_[d][i - 1] > commandRadS) {
      cmd_[d][i] = cmd_[d][i - 1];
      spd_[d][i] = spd_[d][i - 1];
      --i;
    }
    cmd_[d][i] = commandRadS;
    spd_[d][i] = speedCmS;
    ++count_[d];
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
  float speedCmS(float commandRadS) const {
    if (!valid() || !isFiniteF(commandRadS)) return 0.0f;
    const uint8_t d = commandRadS < 0.0f ? 1 : 0;
    const float s = interpolate(cmd_[d], spd_[d], count_[d], absOf(commandRadS));
    return commandRadS < 0.0f ? -s : s;
  }

  /// Signed command (rad/s) that gives the signed speed (cm/s); the inverse of speedCmS().
  float commandRadS(float speedCmS) const {
    if (!valid() || !isFiniteF(speedCmS)) return 0.0f;
    const uint8_t d = speedCmS < 0.0f ? 1 : 0;
    const float c = interpolate(spd_[d], cmd_[d], count_[d], absOf(speedCmS));
    return speedCmS < 0.0f ? -c : c;
  }

  /// Point i (0..pointCount-1) of a direction, for reports and storage.
  float pointCommandRadS(bool backward, uint8_t i) const { return cmd_[backward ? 1 : 0][i]; }
  float pointSpeedCmS(bool backward, uint8_t i) const { return spd_[backward ? 1 : 0][i]; }

 private:
  // y(x) on the polyline (0,0), (xs[0],ys[0]), ... with xs ascending, extended past the end.
  static float interpolate(const float* xs, const float* ys, uint8_t n, float x) {
    float x0 = 0.0f, y0 = 0.0f;
    for (uint8_t i = 0; i < n; ++i) {
      if (x <= xs[i] || i + 1 == n) {
        const float dx = xs[i] - x0;
        if (dx <= 0.0f) return ys[i];
        return y0 + (ys[i] - y0) * (x - x0) / dx;
      }
      x0 = xs[i];
      y0 = ys[i];
    }
    return 0.0f;
  }

  float cmd_[2][kMaxPoints] = {};
  float spd_[2][kMaxPoints] = {};
  uint8_t count_[2] = {0, 0};
};

}  // namespace encoderless

#endif  // ENCODERLESS_MOTION_SPEED_MODEL_H
