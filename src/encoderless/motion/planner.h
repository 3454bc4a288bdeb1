// Non-blocking motion planner: straight lines, in-place turns, arcs, circles and squares in cm and
// degrees. With no wheel encoders, distance is the integral over time of the speed the calibrated
// model gives for what was actually sent to the wheels, ramps and saturation scaling included, so
// short segments are neither over- nor under-driven. The gyro holds the heading: every segment's
// heading target is absolute, so one turn's error does not carry into the next.
#ifndef ENCODERLESS_MOTION_PLANNER_H
#define ENCODERLESS_MOTION_PLANNER_H

#include <math.h>
#include <stdint.h>

#include "../control/pid.h"
#include "../core/angle.h"
#include "../core/numeric.h"
#include "../core/ring_buffer.h"
#include "../core/status.h"
#include "../core/timing.h"
#include "../motor/mixer.h"
#include "segment.h"
#include "speed_model.h"

namespace encoderless {

/// Tunables of the planner; the defaults suit a GNBot-sized robot (5 cm/s, 9 cm wheel base).
struct PlannerConfig {
  float cruiseSpeedCmS = 5.0f;      ///< speed when a command gives none, cm/s
  float accelCmS2 = 10.0f;          ///< ramp in and out of every segment, cm/s^2 (> 0)
  float minSpeedCmS = 1.0f;         ///< the ramp down never goes below this, so a segment ends
  float turnRateLimitDps = 0.0f;    ///< in-place turn rate limit, deg/s (0: what the motors give)
  float turnToleranceDeg = 1.0f;    ///< a turn is done when |error| stays below this ...
  float turnRateToleranceDps = 4.0f;///< ... and |rate| below this ...
  float turnSettleS = 0.15f;        ///< ... for this long
  float stallRateDps = 2.0f;        ///< a turn that rotates slower than this ...
  float stallErrorDeg = 5.0f;       ///< ... while still this far off ...
  float stallTimeS = 1.0f;          ///< ... for this long has stalled
  float timeoutFactor = 2.0f;       ///< timeout = factor * expected time + margin
  float timeoutMarginS = 3.0f;
  float rateFilterS = 0.05f;        ///< time constant of the measured yaw-rate low-pass, s
};

/// The planner drives `Motors`, any type with
///   MixResult drive(float forwardRadS, float yawRateDps);  void stop();  float maxYawRateDps() const;
/// (the Mixer in motor/mixer.h). It reads the heading from the caller at every update.
template <class Motors>
class MotionPlanner {
 public:
  static const uint8_t kQueueSize = 8;  // a square is 8 segments

  explicit MotionPlanner(Motors& motors) : motors_(motors) {}

  void setSpeedModel(const SpeedModel& m) { speed_ = m; }
  const SpeedModel& speedModel() const { return speed_; }
  /// Heading PID gains (error in deg, output in deg/s), e.g. from the auto-tuner.
  void setHeadingGains(const PidGains& g) { pid_.setGains(g); }
  const PidGains& headingGains() const { return pid_.gains(); }
  void setConfig(const PlannerConfig& c) { cfg_ = c; }
  const PlannerConfig& config() const { return cfg_; }

  /// Take the current yaw (deg) as the heading target and forget any queued motion.
  void begin(uint32_t nowUs, float yawDeg) {
    queue_.clear();
    running_ = false;
    status_ = Status::Ok;
    targetDeg_ = yawDeg;
    lastUs_ = nowUs;
    lastYaw_ = yawDeg;
    rateDps_ = 0.0f;
    haveLast_ = true;
    begun_ = true;
  }

  // ---- commands: each queues segments and returns at once (QueueFull / InvalidArgument) ----

  /// Drive `cm` (negative = backward) at `cmPerS` (0: the cruise speed), holding the heading.
  Status straight(float cm, float cmPerS = 0.0f) { return push(SegmentKind::Straight, cm, cmPerS, 0.0f, 0.0f, 0.0f); }
  /// Turn in place by `deg` (CCW positive, any size: 270 turns 270 deg CCW, 360 a full turn)
  /// relative to the current heading target. Relies on the yaw given to update() being continuous.
  Status turn(float deg) { return push(SegmentKind::Turn, 0.0f, 0.0f, deg, 0.0f, 0.0f); }
  /// Drive `cm` while the heading turns by `deg`, the target interpolated along the distance.
  Status arc(float cm, float deg, float cmPerS = 0.0f) { return push(SegmentKind::Arc, cm, cmPerS, deg, 0.0f, 0.0f); }
  /// A full circle of the given diameter, turning left (negative diameter: right), as one arc.
  Status circle(float diameterCm, float cmPerS = 0.0f) {
    return arc(kPi * absOf(diameterCm), diameterCm < 0.0f ? -360.0f : 360.0f, cmPerS);
  }
  /// Four times (straight `sideCm`, turn 90 deg left; negative side: right turns).
  Status square(float sideCm, float cmPerS = 0.0f) {
    if (queue_.size() + 8 > kQueueSize) return Status::QueueFull;
    const float turnDeg = sideCm < 0.0f ? -90.0f : 90.0f;
    for (uint8_t i = 0; i < 4; ++i) {
      Status s = straight(absOf(sideCm), cmPerS);
      if (s == Status::Ok) s = turn(turnDeg);
      if (s != Status::Ok) return s;
    }
    return Status::Ok;
  }
  /// Drive at `cmPerS` (signed) while the heading target turns at `dps`, for `durationS`
  /// seconds, or until stop() when durationS is 0.
  Status drive(float cmPerS, float dps, float durationS = 0.0f) {
    return push(SegmentKind::Drive, 0.0f, cmPerS, 0.0f, dps, durationS);
  }
  /// Stand still for `seconds`.
  Status pause(float seconds) { return push(SegmentKind::Pause, 0.0f, 0.0f, 0.0f, 0.0f, seconds); }

  /// Stop now: the queue is emptied and the motors stopped. The heading target stays.
  void stop() {
    queue_.clear();
    running_ = false;
    status_ = Status::Ok;
    speedCmS_ = 0.0f;
    motors_.stop();
  }

  /// Advance the motion: call as often as possible (>= 50 Hz) with the current time and the
  /// continuous yaw (deg). Returns Busy while moving, Ok when idle, and Timeout or Stalled when a
  /// segment failed (the queue is then emptied, motors stopped, and the status kept until the next
  /// command). Never blocks.
  Status update(uint32_t nowUs, float yawDeg) {
    if (!begun_) begin(nowUs, yawDeg);
    const float dtS = haveLast_ ? elapsedS(nowUs, lastUs_) : 0.0f;
    if (dtS > 0.0f) {
      const float raw = angleDiffDeg(yawDeg, lastYaw_) / dtS;
      const float a = cfg_.rateFilterS > 0.0f ? dtS / (cfg_.rateFilterS + dtS) : 1.0f;
      rateDps_ += (raw - rateDps_) * a;
      // What the wheels were given since the last update moved the robot (ramps included).
      doneCm_ += absOf(lastSpeedCmS_) * dtS;
    }
    lastUs_ = nowUs;
    lastYaw_ = yawDeg;
    haveLast_ = true;

    if (!running_ && !startNext(nowUs)) {
      lastSpeedCmS_ = 0.0f;
      return status_;
    }
    segUs_ = elapsedUs(nowUs, segStartUs_);
    if (segUs_ > timeoutUs_) return fail(Status::Timeout);

    switch (seg_.kind) {
      case SegmentKind::Straight:
      case SegmentKind::Arc: return updateDistance(dtS, yawDeg, nowUs);
      case SegmentKind::Turn: return updateTurn(dtS, yawDeg, nowUs);
      case SegmentKind::Drive: return updateDrive(dtS, yawDeg, nowUs);
      case SegmentKind::Pause:
        motors_.stop();
        lastSpeedCmS_ = 0.0f;
        if (segUs_ >= secondsToUs(seg_.durationS)) finish(nowUs);
        return Status::Busy;
      case SegmentKind::None: break;
    }
    return finish(nowUs);
  }

  /// Nothing running and nothing queued.
  bool isDone() const { return !running_ && queue_.empty(); }
  /// Result so far: Busy, Ok, or the failure of the last segment that failed.
  Status status() const { return running_ ? Status::Busy : status_; }
  SegmentKind currentSegment() const { return running_ ? seg_.kind : SegmentKind::None; }
  uint8_t queued() const { return queue_.size(); }
  /// Heading target now (deg, continuous): where the robot should point.
  float targetHeadingDeg() const { return running_ ? currentTarget_ : targetDeg_; }
  /// Distance covered in the current (or last) distance segment, cm, by the speed model.
  float segmentDistanceCm() const { return doneCm_; }
  /// Measured yaw rate (deg/s, low-passed).
  float yawRateDps() const { return rateDps_; }
  /// Commanded robot speed (cm/s, signed) in the last update.
  float commandedSpeedCmS() const { return lastSpeedCmS_; }

 private:
  Status push(SegmentKind k, float cm, float v, float deg, float dps, float durS) {
    if (!isFiniteF(cm) || !isFiniteF(v) || !isFiniteF(deg) || !isFiniteF(dps) || !isFiniteF(durS) || durS < 0.0f)
      return Status::InvalidArgument;
    if (queue_.full()) return Status::QueueFull;
    if (!running_ && queue_.empty()) status_ = Status::Ok;
    Segment s = {k, cm, absOf(v), deg, dps, durS};
    if (k == SegmentKind::Drive) s.speedCmS = v;
    queue_.push(s);
    return Status::Ok;
  }

  bool startNext(uint32_t nowUs) {
    Segment s;
    if (!queue_.pop(s)) return false;
    seg_ = s;
    running_ = true;
    status_ = Status::Busy;
    segStartUs_ = nowUs;
    segUs_ = 0;
    settleUs_ = 0;
    stallUs_ = 0;
    // Rolling on from a distance segment: what was driven past its end belongs to this one.
    doneCm_ = carry_ ? doneCm_ - carryFromCm_ : 0.0f;
    carry_ = false;
    startTarget_ = targetDeg_;
    currentTarget_ = targetDeg_;
    if (seg_.kind != SegmentKind::Drive && !(seg_.speedCmS > 0.0f)) seg_.speedCmS = cfg_.cruiseSpeedCmS;
    pid_.reset();
    pid_.setOutputLimit(turnLimitDps());
    timeoutUs_ = secondsToUs(cfg_.timeoutFactor * expectedS() + cfg_.timeoutMarginS);
    if (seg_.kind == SegmentKind::Drive && seg_.durationS <= 0.0f) timeoutUs_ = 0xFFFFFFFFu;
    return true;
  }

  float turnLimitDps() const {
    const float m = motors_.maxYawRateDps();
    return cfg_.turnRateLimitDps > 0.0f && cfg_.turnRateLimitDps < m ? cfg_.turnRateLimitDps : m;
  }

  float expectedS() const {
    switch (seg_.kind) {
      case SegmentKind::Straight:
      case SegmentKind::Arc: {
        const float v = seg_.speedCmS;
        const float ramp = cfg_.accelCmS2 > 0.0f ? v / cfg_.accelCmS2 : 0.0f;
        const float move = absOf(seg_.distanceCm) / (v > cfg_.minSpeedCmS ? v : cfg_.minSpeedCmS);
        return move + ramp + (seg_.kind == SegmentKind::Arc ? absOf(seg_.headingDeltaDeg) / maxOf(turnLimitDps(), 1.0f) : 0.0f);
      }
      case SegmentKind::Turn: return absOf(seg_.headingDeltaDeg) / maxOf(0.5f * turnLimitDps(), 1.0f) + 1.0f;
      case SegmentKind::Drive:
      case SegmentKind::Pause: return seg_.durationS;
      case SegmentKind::None: break;
    }
    return 0.0f;
  }

  // Speed along a ramp in, cruise and ramp out to the end of the remaining distance.
  float rampSpeed(float dtS, float remainingCm) {
    const float a = cfg_.accelCmS2 > 0.0f ? cfg_.accelCmS2 : 1e6f;
    float v = minOf(seg_.speedCmS, sqrtf(2.0f * a * maxOf(remainingCm, 0.0f)));
    v = maxOf(v, minOf(cfg_.minSpeedCmS, seg_.speedCmS));
    const float up = absOf(speedCmS_) + a * dtS;
    return minOf(v, up);
  }

  Status updateDistance(float dtS, float yawDeg, uint32_t nowUs) {
    const float total = absOf(seg_.distanceCm);
    const float v = rampSpeed(dtS, total - doneCm_);
    // End when the next step would pass the goal by more than it falls short now.
    if (doneCm_ + 0.5f * v * dtS >= total) return finish(nowUs);
    const float frac = total > 0.0f ? doneCm_ / total : 1.0f;
    currentTarget_ = startTarget_ + seg_.headingDeltaDeg * frac;
    const float feedForwardDps = total > 0.0f ? seg_.headingDeltaDeg / total * v : 0.0f;
    const float sign = seg_.distanceCm < 0.0f ? -1.0f : 1.0f;
    command(sign * v, feedForwardDps, dtS, yawDeg);
    return Status::Busy;
  }

  Status updateTurn(float dtS, float yawDeg, uint32_t nowUs) {
    currentTarget_ = startTarget_ + seg_.headingDeltaDeg;
    // The yaw is continuous, so the rotation still to go is the plain difference: turn(270) turns
    // 270 deg CCW and turn(360) a full circle, where a wrapped error would take the short way or
    // see nothing to do. The PID gets a target at most 170 deg ahead, which it drives toward.
    const float togo = currentTarget_ - yawDeg;
    const float err = absOf(togo);
    const uint32_t stepUs = secondsToUs(dtS);
    settleUs_ = (err < cfg_.turnToleranceDeg && absOf(rateDps_) < cfg_.turnRateToleranceDps) ? settleUs_ + stepUs : 0;
    if (settleUs_ >= secondsToUs(cfg_.turnSettleS)) return finish(nowUs);
    stallUs_ = (err > cfg_.stallErrorDeg && absOf(rateDps_) < cfg_.stallRateDps) ? stallUs_ + stepUs : 0;
    if (stallUs_ >= secondsToUs(cfg_.stallTimeS)) return fail(Status::Stalled);
    command(0.0f, 0.0f, dtS, yawDeg, yawDeg + clamp(togo, -170.0f, 170.0f));
    return Status::Busy;
  }

  Status updateDrive(float dtS, float yawDeg, uint32_t nowUs) {
    if (seg_.durationS > 0.0f && segUs_ >= secondsToUs(seg_.durationS)) return finish(nowUs);
    currentTarget_ += seg_.yawRateDps * dtS;
    const float a = cfg_.accelCmS2 > 0.0f ? cfg_.accelCmS2 : 1e6f;
    const float want = seg_.speedCmS;
    const float v = speedCmS_ + clamp(want - speedCmS_, -a * dtS, a * dtS);
    command(v, seg_.yawRateDps, dtS, yawDeg);
    return Status::Busy;
  }

  // Heading PID plus feed-forward. What gets integrated is the speed of what the mixer actually
  // gave each wheel: the model is per wheel (a wheel at command c rolls at speedCmS(c)), and the
  // robot moves at the mean of its wheels. While turning, the wheels run at c - y and c + y, and on
  // a curved servo response their mean speed is not the speed at c (5 % off on a 30 cm circle with
  // the GNBot's measured curve), so integrating speedCmS(c) would misjudge every arc.
  void command(float signedSpeedCmS, float feedForwardDps, float dtS, float yawDeg) {
    command(signedSpeedCmS, feedForwardDps, dtS, yawDeg, currentTarget_);
  }
  void command(float signedSpeedCmS, float feedForwardDps, float dtS, float yawDeg, float pidTargetDeg) {
    const float corr = pid_.updateHeading(pidTargetDeg, yawDeg, dtS, lastSaturated_);
    const float forwardRadS = speed_.commandRadS(signedSpeedCmS);
    const MixResult m = motors_.drive(forwardRadS, feedForwardDps + corr);
    lastSaturated_ = m.yawSaturated;
    speedCmS_ = signedSpeedCmS;
    // The left wheel rolls forward for a negative contribution (mixer: left = y - c, right = y + c).
    lastSpeedCmS_ = 0.5f * (speed_.speedCmS(-m.leftRadS) + speed_.speedCmS(m.rightRadS));
  }

  Status finish(uint32_t nowUs) {
    (void)nowUs;
    if (seg_.kind == SegmentKind::Turn || seg_.kind == SegmentKind::Arc) targetDeg_ = startTarget_ + seg_.headingDeltaDeg;
    else if (seg_.kind == SegmentKind::Drive) targetDeg_ = currentTarget_;
    running_ = false;
    const bool more = !queue_.empty();
    // Keep rolling into a following distance segment; otherwise stop the wheels.
    const bool distance = seg_.kind == SegmentKind::Straight || seg_.kind == SegmentKind::Arc;
    const bool rollOn = more && distance &&
                        (queue_.oldest().kind == SegmentKind::Straight || queue_.oldest().kind == SegmentKind::Arc);
    if (rollOn) {
      carry_ = true;
      carryFromCm_ = absOf(seg_.distanceCm);
    } else {
      motors_.stop();
      speedCmS_ = 0.0f;
      lastSpeedCmS_ = 0.0f;
    }
    status_ = more ? Status::Busy : Status::Ok;
    return status_;
  }

  Status fail(Status why) {
    targetDeg_ = seg_.kind == SegmentKind::Turn ? startTarget_ + seg_.headingDeltaDeg : currentTarget_;
    stop();
    lastSpeedCmS_ = 0.0f;
    status_ = why;
    return why;
  }

  Motors& motors_;
  SpeedModel speed_;
  Pid pid_;
  PlannerConfig cfg_;
  RingBuffer<Segment, kQueueSize> queue_;
  Segment seg_ = {SegmentKind::None, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  Status status_ = Status::Ok;
  uint32_t lastUs_ = 0, segStartUs_ = 0, segUs_ = 0, timeoutUs_ = 0, settleUs_ = 0, stallUs_ = 0;
  float targetDeg_ = 0.0f, startTarget_ = 0.0f, currentTarget_ = 0.0f;
  float lastYaw_ = 0.0f, rateDps_ = 0.0f;
  float doneCm_ = 0.0f, speedCmS_ = 0.0f, lastSpeedCmS_ = 0.0f;
  float carryFromCm_ = 0.0f;
  bool running_ = false, haveLast_ = false, begun_ = false, lastSaturated_ = false, carry_ = false;
};

}  // namespace encoderless

#endif  // ENCODERLESS_MOTION_PLANNER_H
