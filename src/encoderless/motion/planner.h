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
  /// Commands are recomputed at most this often, s (0: at every update). A loop much faster than
  /// the gyro's samples would see the heading as a staircase: the PID's derivative turns each step
  /// into a spike, the servos latch whichever command is current at their 50 Hz frame, and arcs
  /// come out up to 8 % too large. Between control steps update() returns at once.
  float controlPeriodS = 0.01f;
};

/// The planner drives `Motors`, any type with
///   MixResult drive(float forwardRadS, float yawRateDps);  void stop();  float maxYawRateDps() const;
/// (the Mixer in motor/mixer.h). It reads the heading from the caller at every update.
template <class Motors>
class MotionPlanner {
 public:
  static const uint8_t kQueueSize = 8;  // a square is 8 segments

  constexpr explicit MotionPlanner(Motors& motors) : motors_(motors), st_() {}

  void setSpeedModel(const SpeedModel& m) { speed_ = m; }
  const SpeedModel& speedModel() const { return speed_; }
  /// Heading PID gains (error in deg, output in deg/s), e.g. from the auto-tuner.
  void setHeadingGains(const PidGains& g) { pid_.setGains(g); }
  const PidGains& headingGains() const { return pid_.gains(); }
  void setConfig(const PlannerConfig& c) { cfg_ = c; }
  const PlannerConfig& config() const { return cfg_; }

  /// Take the current yaw (deg) as the heading target and forget any queued motion.
  void begin(uint32_t nowUs, float yawDeg) {
    stop();
    st_.targetDeg = yawDeg;
    st_.lastUs = nowUs;
    st_.lastYaw = yawDeg;
    st_.rateDps = 0.0f;
    st_.begun = true;
  }

  // ---- commands: each queues segments and returns at once (QueueFull / InvalidArgument) ----

  /// Drive `cm` (negative = backward) at `cmPerS` (0: the cruise speed), holding the heading.
  Status straight(float cm, float cmPerS = 0.0f) { return pushPath(SegmentKind::Straight, cm, cmPerS, 0.0f); }
  /// Turn in place by `deg` (CCW positive, any size: 270 turns 270 deg CCW, 360 a full turn)
  /// relative to the current heading target. Relies on the yaw given to update() being continuous.
  Status turn(float deg) { return push(SegmentKind::Turn, 0.0f, 0.0f, deg); }
  /// Drive `cm` while the heading turns by `deg`, the target interpolated along the distance.
  Status arc(float cm, float deg, float cmPerS = 0.0f) { return pushPath(SegmentKind::Arc, cm, cmPerS, deg); }
  /// A full circle of the given diameter, turning left (negative diameter: right), as one arc.
  Status circle(float diameterCm, float cmPerS = 0.0f) {
    return arc(kPi * absOf(diameterCm), diameterCm < 0.0f ? -360.0f : 360.0f, cmPerS);
  }
  /// Four times (straight `sideCm`, turn 90 deg left; negative side: right turns).
  Status square(float sideCm, float cmPerS = 0.0f) {
    if (queue_.size() + 8 > kQueueSize) return Status::QueueFull;
    const float turnDeg = sideCm < 0.0f ? -90.0f : 90.0f;
    Status s = Status::Ok;
    for (uint8_t i = 0; i < 4 && s == Status::Ok; ++i) {
      s = straight(absOf(sideCm), cmPerS);
      if (s == Status::Ok) s = turn(turnDeg);
    }
    return s;
  }
  /// Drive at `cmPerS` (signed) while the heading target turns at `dps`, for `durationS`
  /// seconds, or until stop() when durationS is 0.
  Status drive(float cmPerS, float dps, float durationS = 0.0f) {
    return durationS < 0.0f ? Status::InvalidArgument : push(SegmentKind::Drive, durationS, cmPerS, dps);
  }
  /// Stand still for `seconds`.
  Status pause(float seconds) {
    return seconds < 0.0f ? Status::InvalidArgument : push(SegmentKind::Pause, seconds, 0.0f, 0.0f);
  }

  /// Stop now: the queue is emptied and the motors stopped. The heading target becomes where the
  /// interrupted segment was aiming (a turn's end, a drive's or arc's heading so far).
  void stop() {
    if (st_.running) st_.targetDeg = st_.seg.kind == SegmentKind::Turn ? st_.startTarget + st_.seg.headingDeltaDeg : st_.currentTarget;
    queue_.clear();
    st_.running = false;
    st_.carry = false;
    st_.status = Status::Ok;
    halt();
  }

  /// Advance the motion: call as often as possible (at least every controlPeriodS) with the time and the
  /// continuous yaw (deg). Returns Busy while moving, Ok when idle, and Timeout or Stalled when a
  /// segment failed (the queue is then emptied, motors stopped, and the status kept until the next
  /// command). Never blocks.
  Status update(uint32_t nowUs, float yawDeg) {
    if (!st_.begun) begin(nowUs, yawDeg);
    const float dtS = elapsedS(nowUs, st_.lastUs);
    if (dtS < cfg_.controlPeriodS) return st_.running || !queue_.empty() ? Status::Busy : st_.status;
    st_.lastUs = nowUs;
    if (dtS > 0.0f) {
      const float raw = angleDiffDeg(yawDeg, st_.lastYaw) / dtS;
      st_.rateDps += (raw - st_.rateDps) * (dtS / (maxOf(cfg_.rateFilterS, 0.0f) + dtS));
      // What the wheels were given since the last update moved the robot (ramps included).
      st_.doneCm += absOf(st_.lastSpeedCmS) * dtS;
    }
    st_.lastYaw = yawDeg;

    if (!st_.running && !startNext(nowUs)) return st_.status;
    const float segS = elapsedS(nowUs, st_.segStartUs);
    if (segS > st_.timeoutS) return fail(Status::Timeout);

    float v = 0.0f, feedForwardDps = 0.0f;  // path speed (signed, cm/s) and yaw feed-forward
    float pidTarget = st_.currentTarget;
    switch (st_.seg.kind) {
      case SegmentKind::Straight:
      case SegmentKind::Arc: {
        const float total = absOf(st_.seg.distanceCm);
        v = rampSpeed(dtS, total - st_.doneCm);
        // End when the next step would pass the goal by more than it falls short now.
        if (st_.doneCm + 0.5f * v * dtS >= total) return finish();
        const float degPerCm = st_.seg.headingDeltaDeg / total;
        st_.currentTarget = st_.startTarget + degPerCm * st_.doneCm;
        feedForwardDps = degPerCm * v;
        if (st_.seg.distanceCm < 0.0f) v = -v;
        pidTarget = st_.currentTarget;
        break;
      }
      case SegmentKind::Drive: {
        if (st_.seg.durationS > 0.0f && segS >= st_.seg.durationS) return finish();
        feedForwardDps = st_.seg.yawRateDps;
        st_.currentTarget += feedForwardDps * dtS;
        const float dv = accelCmS2() * dtS;
        v = st_.speedCmS + clamp(st_.seg.speedCmS - st_.speedCmS, -dv, dv);
        pidTarget = st_.currentTarget;
        break;
      }
      case SegmentKind::Turn: {
        // The yaw is continuous, so the rotation still to go is the plain difference: turn(270)
        // turns 270 deg CCW and turn(360) a full circle, where a wrapped error would take the short
        // way or see nothing to do. The PID gets a target at most 170 deg ahead.
        st_.currentTarget = st_.startTarget + st_.seg.headingDeltaDeg;
        const float togo = st_.currentTarget - yawDeg;
        const float err = absOf(togo), rate = absOf(st_.rateDps);
        st_.settleS = (err < cfg_.turnToleranceDeg && rate < cfg_.turnRateToleranceDps) ? st_.settleS + dtS : 0.0f;
        if (st_.settleS >= cfg_.turnSettleS) return finish();
        st_.stallS = (err > cfg_.stallErrorDeg && rate < cfg_.stallRateDps) ? st_.stallS + dtS : 0.0f;
        if (st_.stallS >= cfg_.stallTimeS) return fail(Status::Stalled);
        pidTarget = yawDeg + clamp(togo, -170.0f, 170.0f);
        break;
      }
      case SegmentKind::Pause:
        if (segS >= st_.seg.durationS) return finish();
        return Status::Busy;
      case SegmentKind::None: return finish();
    }
    command(v, feedForwardDps, dtS, yawDeg, pidTarget);
    return Status::Busy;
  }

  /// Nothing running and nothing queued.
  bool isDone() const { return !st_.running && queue_.empty(); }
  /// Result so far: Busy, Ok, or the failure of the last segment that failed.
  Status status() const { return st_.running ? Status::Busy : st_.status; }
  SegmentKind currentSegment() const { return st_.running ? st_.seg.kind : SegmentKind::None; }
  uint8_t queued() const { return queue_.size(); }
  /// Heading target now (deg, continuous): where the robot should point.
  float targetHeadingDeg() const { return st_.running ? st_.currentTarget : st_.targetDeg; }
  /// Distance covered in the current (or last) distance segment, cm, by the speed model.
  float segmentDistanceCm() const { return st_.doneCm; }
  /// Measured yaw rate (deg/s, low-passed).
  float yawRateDps() const { return st_.rateDps; }
  /// Commanded robot speed (cm/s, signed) in the last update.
  float commandedSpeedCmS() const { return st_.lastSpeedCmS; }

 private:
  static bool isPath(SegmentKind k) { return k == SegmentKind::Straight || k == SegmentKind::Arc; }
  float accelCmS2() const { return cfg_.accelCmS2 > 0.0f ? cfg_.accelCmS2 : 1e6f; }

  Status pushPath(SegmentKind k, float cm, float cmPerS, float deg) {
    const float v = absOf(cmPerS);
    return push(k, cm, v > 0.0f ? v : cfg_.cruiseSpeedCmS, deg);
  }

  Status push(SegmentKind k, float a, float v, float deg) {
    if (!isFiniteF(a + v + deg)) return Status::InvalidArgument;  // a NaN or inf in any of them
    if (queue_.full()) return Status::QueueFull;
    if (!st_.running && queue_.empty()) st_.status = Status::Ok;
    Segment s;
    s.kind = k;
    s.distanceCm = a;
    s.speedCmS = v;
    s.headingDeltaDeg = deg;
    queue_.push(s);
    return Status::Ok;
  }

  bool startNext(uint32_t nowUs) {
    Segment s;
    if (!queue_.pop(s)) return false;
    // Rolling on from a distance segment: what was driven past its end belongs to this one.
    st_.doneCm = st_.carry ? st_.doneCm - absOf(st_.seg.distanceCm) : 0.0f;
    st_.carry = false;
    st_.seg = s;
    st_.running = true;
    st_.status = Status::Busy;
    st_.segStartUs = nowUs;
    st_.settleS = st_.stallS = 0.0f;
    st_.startTarget = st_.currentTarget = st_.targetDeg;
    const float m = motors_.maxYawRateDps();
    const float limit = cfg_.turnRateLimitDps > 0.0f && cfg_.turnRateLimitDps < m ? cfg_.turnRateLimitDps : m;
    pid_.reset();
    pid_.setOutputLimit(limit);
    // Timeout = factor x the time the segment should take + a margin. A turn's own part is at
    // half the rate limit plus a second to settle; an arc's turning counts the same way.
    const SegmentKind k = st_.seg.kind;
    float expectS = st_.seg.durationS;  // Drive, Pause
    if (k != SegmentKind::Drive && k != SegmentKind::Pause) {
      const float v = st_.seg.speedCmS;  // 0 for a turn, whose distance is 0 too
      expectS = absOf(st_.seg.distanceCm) / maxOf(maxOf(v, cfg_.minSpeedCmS), 0.01f) + v / accelCmS2() +
                absOf(st_.seg.headingDeltaDeg) / maxOf(0.5f * limit, 1.0f) + (k == SegmentKind::Turn ? 1.0f : 0.0f);
    }
    if (k == SegmentKind::Pause) halt();
    st_.timeoutS = cfg_.timeoutFactor * expectS + cfg_.timeoutMarginS;
    if (st_.seg.kind == SegmentKind::Drive && !(st_.seg.durationS > 0.0f)) st_.timeoutS = 3e38f;  // until stop()
    return true;
  }

  // Speed along a ramp in, cruise and ramp out to the end of the remaining distance.
  float rampSpeed(float dtS, float remainingCm) const {
    const float a = accelCmS2();
    float v = minOf(st_.seg.speedCmS, sqrtf(2.0f * a * maxOf(remainingCm, 0.0f)));
    v = maxOf(v, minOf(cfg_.minSpeedCmS, st_.seg.speedCmS));
    return minOf(v, absOf(st_.speedCmS) + a * dtS);
  }

  // Heading PID plus feed-forward. What gets integrated is the speed of what the mixer actually
  // gave each wheel: the model is per wheel (a wheel at command c rolls at speedCmS(c)), and the
  // robot moves at the mean of its wheels. While turning, the wheels run at c - y and c + y, and on
  // a curved servo response their mean speed is not the speed at c (5 % off on a 30 cm circle with
  // the GNBot's measured curve), so integrating speedCmS(c) would misjudge every arc.
  void command(float signedSpeedCmS, float feedForwardDps, float dtS, float yawDeg, float pidTargetDeg) {
    const float corr = pid_.updateHeading(pidTargetDeg, yawDeg, dtS, st_.lastSaturated);
    const MixResult m = motors_.drive(speed_.commandRadS(signedSpeedCmS), feedForwardDps + corr);
    st_.lastSaturated = m.yawSaturated;
    st_.speedCmS = signedSpeedCmS;
    // The left wheel rolls forward for a negative contribution (mixer: left = y - c, right = y + c).
    st_.lastSpeedCmS = 0.5f * (speed_.speedCmS(-m.leftRadS) + speed_.speedCmS(m.rightRadS));
  }

  // Motors off, nothing rolling.
  void halt() {
    motors_.stop();
    st_.speedCmS = 0.0f;
    st_.lastSpeedCmS = 0.0f;
  }

  Status finish() {
    // (A straight's and a pause's heading change is 0; a drive's field holds its turn rate.)
    st_.targetDeg = st_.seg.kind == SegmentKind::Drive ? st_.currentTarget : st_.startTarget + st_.seg.headingDeltaDeg;
    st_.running = false;
    const bool more = !queue_.empty();
    // Keep rolling into a following distance segment the same way round; otherwise stop.
    st_.carry = more && isPath(st_.seg.kind) && isPath(queue_.oldest().kind) &&
             (st_.seg.distanceCm < 0.0f) == (queue_.oldest().distanceCm < 0.0f);
    if (!st_.carry) halt();
    st_.status = more ? Status::Busy : Status::Ok;
    return st_.status;
  }

  Status fail(Status why) {
    stop();
    st_.status = why;
    return why;
  }

  Motors& motors_;
  SpeedModel speed_;
  Pid pid_;
  PlannerConfig cfg_;
  RingBuffer<Segment, kQueueSize> queue_;
  // Everything that changes while running: plain data, so the constructor zeroes it in one go
  // (on AVR, member-by-member initialisation costs 4 bytes of flash per byte of state).
  struct State {
    Segment seg;
    uint32_t lastUs, segStartUs;
    float timeoutS, settleS, stallS;          // s
    float targetDeg, startTarget, currentTarget, lastYaw, rateDps;  // deg, deg/s
    float doneCm, speedCmS, lastSpeedCmS;     // cm, cm/s
    Status status;
    bool running, begun, lastSaturated, carry;
  };
  State st_;
};

}  // namespace encoderless

#endif  // ENCODERLESS_MOTION_PLANNER_H
