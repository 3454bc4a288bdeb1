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
#include "../core/status.h"
#include "../core/timing.h"
#include "../motor/mixer.h"
#include "segment.h"
#include "speed_model.h"

// On AVR the planner is a global object, so specialised copies of its member functions would
// address every member absolutely (lds/sts, 4 bytes per byte moved); through `this` a member at an
// offset below 64 costs 2. Hence no clones, and the hot state first.
#if defined(__AVR__)
#define ENCODERLESS_PLANNER_NOCLONE __attribute__((noclone))
#else
#define ENCODERLESS_PLANNER_NOCLONE
#endif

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
  /// Commands held at once. A square is one command (its 8 segments are made as it goes), so a
  /// short queue holds what a sketch asks for while the robot is busy.
  static const uint8_t kQueueSize = 3;

  constexpr explicit MotionPlanner(Motors& motors) : st_(), motors_(motors), q_() {}

  void setSpeedModel(const SpeedModel& m) {
    settle();  // the last step's speed by the model it ran with
    speed_ = m;
    st_.cacheSpeedCmS = st_.cacheCommandRadS = 0.0f;  // 0 -> 0 holds for every model
  }
  const SpeedModel& speedModel() const { return speed_; }
  /// The model to fill in place (e.g. loadSpeedModel() from a calibration) where a copy would not
  /// fit the stack; nothing may step the planner until it is filled.
  SpeedModel& speedModelToFill() {
    settle();
    st_.cacheSpeedCmS = st_.cacheCommandRadS = 0.0f;
    return speed_;
  }
  /// Heading PID gains (error in deg, output in deg/s), e.g. from the auto-tuner.
  void setHeadingGains(const PidGains& g) { pid_.setGains(g); }
  const PidGains& headingGains() const { return pid_.gains(); }
  /// A non-positive accelCmS2 means no ramps (stored as 1e6 cm/s^2), a negative rateFilterS none,
  /// a negative (or NaN) controlPeriodS a control step at every update.
  void setConfig(const PlannerConfig& c) {
    cfg_ = c;
    st_.prepared = false;  // a next segment made from the old config is made again
    if (!(cfg_.accelCmS2 > 0.0f)) cfg_.accelCmS2 = 1e6f;
    accelS2PerCm_ = 1.0f / cfg_.accelCmS2;
    if (!(cfg_.rateFilterS > 0.0f)) cfg_.rateFilterS = 0.0f;
    if (!(cfg_.controlPeriodS > 0.0f)) cfg_.controlPeriodS = 0.0f;
    periodUs_ = firstStepUs(cfg_.controlPeriodS);
  }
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

  // ---- commands: each queues and returns at once (QueueFull / InvalidArgument) ----

  /// Drive `cm` (negative = backward) at `cmPerS` (0: the cruise speed), holding the heading.
  Status straight(float cm, float cmPerS = 0.0f) { return push(SegmentKind::Straight, cm, cmPerS, 0.0f); }
  /// Turn in place by `deg` (CCW positive, any size: 270 turns 270 deg CCW, 360 a full turn)
  /// relative to the current heading target. Relies on the yaw given to update() being continuous.
  Status turn(float deg) { return push(SegmentKind::Turn, 0.0f, 0.0f, deg); }
  /// Drive `cm` while the heading turns by `deg`, the target interpolated along the distance.
  Status arc(float cm, float deg, float cmPerS = 0.0f) { return push(SegmentKind::Arc, cm, cmPerS, deg); }
  /// A full circle of the given diameter, turning left (negative diameter: right), as one arc.
  Status circle(float diameterCm, float cmPerS = 0.0f) {
    return arc(kPi * absOf(diameterCm), __builtin_copysignf(360.0f, diameterCm), cmPerS);
  }
  /// Four times (straight `sideCm`, turn 90 deg left; negative side: right turns). One command.
  Status square(float sideCm, float cmPerS = 0.0f) {
    return push(kSquare, absOf(sideCm), cmPerS, __builtin_copysignf(90.0f, sideCm), 8);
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
    if (st_.running) st_.targetDeg = st_.currentTarget;
    count_ = 0;
    st_.running = false;
    st_.prepared = false;
    st_.carry = false;
    st_.status = Status::Ok;
    halt();
  }

  /// Advance the motion: call as often as possible (at least every controlPeriodS) with the time and the
  /// continuous yaw (deg). Returns Busy while moving, Ok when idle, and Timeout or Stalled when a
  /// segment failed (the queue is then emptied, motors stopped, and the status kept until the next
  /// command). Never blocks.
  ENCODERLESS_ALWAYS_INLINE Status update(uint32_t nowUs, float yawDeg) {
    if (!st_.begun) begin(nowUs, yawDeg);
    // Between control steps: one integer comparison (periodUs_ is the first whole µs count that
    // elapsedS() does not see as shorter than the period), inlined into the caller.
    if (elapsedUs(nowUs, st_.lastUs) < periodUs_) return isDone() ? st_.status : Status::Busy;
    return step(nowUs, yawDeg);
  }

  /// Nothing running and nothing queued.
  bool isDone() const { return !st_.running && count_ == 0; }
  /// update() at nowUs would run a control step (a period has passed since the last); otherwise it
  /// returns at once. For a caller that spreads other work (sensor reads) over the calls between
  /// steps. (Before the first update() the planner begins there, and a step follows only with a
  /// control period of 0.)
  bool stepDue(uint32_t nowUs) const { return st_.begun ? elapsedUs(nowUs, st_.lastUs) >= periodUs_ : periodUs_ == 0; }
  /// Result so far: Busy, Ok, or the failure of the last segment that failed.
  Status status() const { return st_.running ? Status::Busy : st_.status; }
  SegmentKind currentSegment() const { return st_.running ? st_.seg.kind : SegmentKind::None; }
  /// Segments still waiting (a queued square counts its 8).
  uint8_t queued() const {
    uint8_t n = 0;
    for (uint8_t i = 0; i < count_; ++i) n = uint8_t(n + q_[slot(i)].left);
    return n;
  }
  /// Heading target now (deg, continuous): where the robot should point.
  float targetHeadingDeg() const { return st_.running ? st_.currentTarget : st_.targetDeg; }
  /// Distance covered in the current (or last) distance segment, cm, by the speed model.
  float segmentDistanceCm() const { return st_.doneCm; }
  /// Measured yaw rate (deg/s, low-passed).
  float yawRateDps() const { return st_.rateDps; }
  /// Commanded robot speed (cm/s, signed) in the last update.
  float commandedSpeedCmS() const { return st_.wheelsPending ? wheelsSpeedCmS() : st_.lastSpeedCmS; }
  /// Finish the last control step's bookkeeping: the speed the model gives for what the wheels
  /// were sent (the next step integrates it into the distance; up to three model lookups,
  /// ~1,800 cycles on AVR, when the two wheels lie on different segments of the model). The next
  /// step does it first if nothing did before, so calling it is optional: a caller with spare
  /// calls between the steps (Robot::update() in a busy loop) takes it out of the step's call.
  void settle() {
    if (st_.wheelsPending) settleNow();  // (a flag test inline: the calls between steps are many)
  }

 private:
  // A queued square: made into straight, turn, straight, ... as it runs (never a running kind).
  static constexpr SegmentKind kSquare = SegmentKind::None;
  struct Entry {
    Segment seg;
    uint8_t left;  // segments still to make from it (1, or 8..1 for a square)
  };

  // Index of the i-th oldest command (i < kQueueSize), without a division.
  uint8_t slot(uint8_t i) const {
    const uint8_t j = uint8_t(head_ + i);
    return j >= kQueueSize ? uint8_t(j - kQueueSize) : j;
  }
  static bool isPath(SegmentKind k) { return k == SegmentKind::Straight || k == SegmentKind::Arc; }
  static bool backward(float cm) { return __builtin_signbitf(cm) != 0; }  // a bit test, no float compare

  // A path's (straight, arc, square) speed is a magnitude, 0 meaning the cruise speed.
  Status push(SegmentKind k, float a, float v, float deg, uint8_t n = 1) {
    if (uint8_t(k) < uint8_t(SegmentKind::Drive) && k != SegmentKind::Turn) {
      v = absOf(v);
      if (!(v > 0.0f)) v = cfg_.cruiseSpeedCmS;
    }
    if (!isFiniteF(a + v + deg)) return Status::InvalidArgument;  // a NaN or inf in any of them
    if (count_ >= kQueueSize) return Status::QueueFull;
    if (isDone()) st_.status = Status::Ok;
    Entry& e = q_[slot(count_++)];
    e.seg.kind = k;
    e.seg.distanceCm = a;
    e.seg.speedCmS = v;
    e.seg.headingDeltaDeg = deg;
    e.left = n;
    // A command given while nothing runs is made here, outside the control steps (see prepare()).
    if (!st_.running && !st_.prepared && st_.begun) prepare();
    return Status::Ok;
  }

  // The next segment to run, made from the oldest command; false when there is none.
  bool peek(Segment& s) const {
    if (count_ == 0) return false;
    const Entry& e = q_[head_];
    s = e.seg;
    if (s.kind == kSquare) {  // 8 left: a side first, then a turn, ...
      const bool turning = e.left & 1;
      s.kind = turning ? SegmentKind::Turn : SegmentKind::Straight;
      if (turning) s.distanceCm = s.speedCmS = 0.0f;
      else s.headingDeltaDeg = 0.0f;
    }
    return true;
  }

  // One control step (update() without the gate). Not inlined into the caller: there every
  // member access would be to an absolute address, 4 bytes of code per byte moved; through `this`
  // the sketch is ~700 B smaller on AVR.
  __attribute__((noinline)) ENCODERLESS_PLANNER_NOCLONE Status step(uint32_t nowUs, float yawDeg) {
    const float dtS = elapsedS(nowUs, st_.lastUs);
    if (nowUs != st_.lastUs) {
      // Low-pass of the rate dYaw/dt with time constant tau, one division: the yaw is continuous,
      // so the plain difference is the rotation. r + (dYaw - r dt) / (tau + dt), written as
      // (r tau + dYaw) / (tau + dt): one addition less.
      const float dYaw = yawDeg - st_.lastYaw;
      st_.rateDps = (st_.rateDps * cfg_.rateFilterS + dYaw) / (cfg_.rateFilterS + dtS);
      // What the wheels were given since the last update moved the robot (ramps included).
      settle();
      st_.doneCm += absOf(st_.lastSpeedCmS) * dtS;
    }
    st_.lastUs = nowUs;
    st_.lastYaw = yawDeg;

    if (!st_.running && !startNext(nowUs)) return st_.status;
    const SegmentKind k = st_.seg.kind;
    const bool timed = k == SegmentKind::Drive || k == SegmentKind::Pause;  // ends when its time is up
    // limitUs is a drive's or pause's duration (0: a drive until stop()), the others' timeout.
    if (elapsedUs(nowUs, st_.segStartUs) >= st_.limitUs && (st_.limitUs != 0 || k != SegmentKind::Drive)) {
      if (timed) return finish();
      return fail(Status::Timeout);
    }

    float v = 0.0f, feedForwardDps = 0.0f;  // path speed (signed, cm/s) and yaw feed-forward
    float pidTarget = st_.currentTarget;
    if (k == SegmentKind::Turn) {
      // The yaw is continuous, so the rotation still to go is the plain difference: turn(270)
      // turns 270 deg CCW and turn(360) a full circle, where a wrapped error would take the short
      // way or see nothing to do. The PID gets a target at most 170 deg ahead.
      const float togo = st_.currentTarget - yawDeg;
      const float err = absOf(togo), rate = absOf(st_.rateDps);
      // One timer: settling (near the goal) and stalling (far from it) never count at once.
      // (Magnitudes and times: compared as integers, see orderedLess in core/numeric.h.)
      const bool settling = orderedLess(err, cfg_.turnToleranceDeg) && orderedLess(rate, cfg_.turnRateToleranceDps);
      const bool stalling = orderedLess(cfg_.stallErrorDeg, err) && orderedLess(rate, cfg_.stallRateDps);
      if (!(settling || stalling) || settling != st_.holdSettle) st_.holdS = 0.0f;
      st_.holdSettle = settling;
      if (settling || stalling) {
        st_.holdS += dtS;
        if (!orderedLess(st_.holdS, settling ? cfg_.turnSettleS : cfg_.stallTimeS)) return settling ? finish() : fail(Status::Stalled);
      }
      pidTarget = yawDeg + clamp(togo, -170.0f, 170.0f);
    } else if (k == SegmentKind::Pause) {
      return Status::Busy;
    } else {
      // Straight, Arc and Drive share one path: a drive is a path with no end (it starts from
      // rest, after a halt, so its ramp is the same ramp in) whose heading moves with time.
      const bool drive = timed;
      const float remainingCm = drive ? 3e38f : absOf(st_.seg.distanceCm) - st_.doneCm;
      v = rampSpeed(dtS, remainingCm);
      // End when the next step would pass the goal by more than it falls short now:
      // 0.5 v dt >= remaining, doubled on both sides (exact: a factor of 2 only shifts exponents).
      if (!orderedLess(v * dtS, twice(remainingCm))) return finish();
      // A straight's (and a straight drive's) target stays where it started: no arithmetic.
      if (magnitudeBits(st_.headingRate) != 0) {
        const float progress = drive ? elapsedS(nowUs, st_.segStartUs) : st_.doneCm;  // s or cm
        st_.currentTarget = st_.targetDeg + st_.headingRate * progress;
        feedForwardDps = drive ? st_.headingRate : st_.headingRate * v;
      }
      v = __builtin_copysignf(v, drive ? st_.seg.speedCmS : st_.seg.distanceCm);
      pidTarget = st_.currentTarget;
    }
    command(v, feedForwardDps, dtS, yawDeg, pidTarget);
    return Status::Busy;
  }

  // The next segment starts at this step: made now unless the last one's end made it already.
  ENCODERLESS_PLANNER_NOCLONE bool startNext(uint32_t nowUs) {
    // (New motor maps since: a new PID limit and turn timeout. The other inputs reset prepared.)
    if ((!st_.prepared || floatBits(motors_.maxYawRateDps()) != floatBits(st_.preparedYawDps)) && !prepare())
      return false;
    st_.prepared = false;
    Entry& e = q_[head_];
    if (--e.left == 0) {
      head_ = slot(1);
      --count_;
    }
    // Rolling on from a distance segment: what was driven past its end belongs to this one.
    st_.doneCm = st_.carry ? st_.doneCm - st_.carryCm : 0.0f;
    st_.carry = false;
    st_.running = true;
    st_.status = Status::Busy;
    st_.segStartUs = nowUs;
    st_.holdS = 0.0f;
    if (st_.seg.kind == SegmentKind::Pause) halt();
    return true;
  }

  // What a segment's steps need that does not change while it runs: its heading target and rate,
  // ramp-out term, PID limit and timeout (two divisions, ~2,300 cycles on AVR). finish() does it
  // when a segment ends with another queued, in that step (which sends no command), and push()
  // for a command given while idle, not the segment's first step, which attaches the servos and
  // starts the ramp: the slowest step. It depends on no time, only on the segment, the heading
  // target, the config and the motors' yaw limit: stop(), begin() and setConfig() drop it, and
  // startNext() makes it again if the limit changed. What is shown while idle (the queue, the
  // distance, the heading target) changes only at startNext(). (Called from three places: out
  // of line.)
  // The oldest command's next segment into st_.seg; false when there is none.
  __attribute__((noinline)) ENCODERLESS_PLANNER_NOCLONE bool prepare() {
    Segment s;
    if (!peek(s)) return false;
    st_.prepared = true;
    st_.seg = s;
    const SegmentKind k = s.kind;
    // A turn aims at its end from the start; a path's target moves along it from targetDeg.
    st_.currentTarget = st_.targetDeg + (k == SegmentKind::Turn ? s.headingDeltaDeg : 0.0f);
    // (A path of length 0 ends at its first update, before its rate is used; a straight's rate is
    // 0 with no division.)
    st_.headingRate = k == SegmentKind::Drive ? s.yawRateDps
                      : (isPath(k) && magnitudeBits(s.headingDeltaDeg) != 0 ? s.headingDeltaDeg / absOf(s.distanceCm) : 0.0f);
    const float v = absOf(s.speedCmS);
    st_.halfSpeedSq = 0.5f * v * v;
    // The heading PID's output limit: the configured turn-rate limit if set and below what the
    // motors give, else theirs.
    const float m = motors_.maxYawRateDps();
    st_.preparedYawDps = m;
    const float lim = cfg_.turnRateLimitDps;
    const float limit = floatBits(lim) > 0 && orderedLess(lim, m) ? lim : m;
    pid_.reset();
    pid_.setOutputLimit(limit);
    float limitS = s.durationS;  // Drive (0: until stop()), Pause
    if (k != SegmentKind::Drive && k != SegmentKind::Pause) {
      // Timeout = factor x the time the segment should take + a margin. A turn's own part is at
      // half the rate limit plus a second to settle; an arc's turning counts the same way. (The
      // ramp never makes a path faster than asked, so its own speed sets the time.) A part a
      // segment does not have (a straight's turning, a turn's distance and speed) costs no division.
      float expectS = k == SegmentKind::Turn ? 1.0f : 0.0f;
      if (magnitudeBits(s.distanceCm) != 0) expectS += absOf(s.distanceCm) / orderedMax(v, 0.01f) + v * accelS2PerCm_;
      if (magnitudeBits(s.headingDeltaDeg) != 0) expectS += absOf(s.headingDeltaDeg) / orderedMax(0.5f * limit, 1.0f);
      limitS = cfg_.timeoutFactor * expectS + cfg_.timeoutMarginS;
    }
    st_.limitUs = secondsToUs(orderedMin(limitS, 4000.0f));  // within uint32_t microseconds
    return true;
  }

  // Speed along a ramp in, cruise and ramp out to the end of the remaining distance, never below
  // the minimum speed. Per step one multiply for the ramp out (a r < v^2 / 2 is 2 a r < v^2
  // exactly), whose square root is only taken on it, and at speed (the last step as fast as v or
  // faster) none for the ramp in: the sum could only be larger.
  ENCODERLESS_PLANNER_NOCLONE float rampSpeed(float dtS, float remainingCm) const {
    const float a = cfg_.accelCmS2;
    const float target = absOf(st_.seg.speedCmS);  // a drive's is signed
    float v = target;
    const float ar = a * orderedMax(remainingCm, 0.0f);
    if (orderedLess(ar, st_.halfSpeedSq)) v = sqrtf(twice(ar));
    v = orderedMax(v, orderedMin(cfg_.minSpeedCmS, target));
    const float last = absOf(st_.speedCmS);
    return orderedLess(last, v) ? orderedMin(v, last + a * dtS) : v;
  }

  // Heading PID plus feed-forward. What gets integrated is the speed of what the mixer actually
  // gave each wheel: the model is per wheel (a wheel at command c rolls at speedCmS(c)), and the
  // robot moves at the mean of its wheels. While turning, the wheels run at c - y and c + y, and on
  // a curved servo response their mean speed is not the speed at c (5 % off on a 30 cm circle with
  // the GNBot's measured curve), so integrating speedCmS(c) would misjudge every arc.
  //
  // The speed's command is kept from the last step: at cruise it does not change. With no speed
  // asked (a turn, a drive on the spot) the robot is taken to stand: nothing uses a turn's
  // distance, and it saves the two lookups.
  ENCODERLESS_PLANNER_NOCLONE void command(float signedSpeedCmS, float feedForwardDps, float dtS, float yawDeg, float pidTargetDeg) {
    const float corr = pid_.updateHeading(pidTargetDeg, yawDeg, dtS, st_.lastSaturated);
    if (floatBits(signedSpeedCmS) != floatBits(st_.cacheSpeedCmS)) {
      st_.cacheSpeedCmS = signedSpeedCmS;
      st_.cacheCommandRadS = speed_.commandRadS(signedSpeedCmS);
    }
    // (A straight's feed-forward is 0: no addition.)
    const MixResult m = motors_.drive(st_.cacheCommandRadS, magnitudeBits(feedForwardDps) != 0 ? feedForwardDps + corr : corr);
    st_.lastSaturated = m.yawSaturated;
    st_.speedCmS = signedSpeedCmS;
    // The left wheel rolls forward for a negative contribution (mixer: left = y - c, right = y + c).
    st_.wheelL = -m.leftRadS;
    st_.wheelR = m.rightRadS;
    st_.wheelF = m.forwardRadS;
    st_.wheelScaled = m.speedScaled;
    st_.wheelsPending = true;  // see settle()
  }

  __attribute__((noinline)) ENCODERLESS_PLANNER_NOCLONE void settleNow() {
    st_.lastSpeedCmS = wheelsSpeedCmS();
    st_.wheelsPending = false;
  }

  // The robot's speed for what the last step sent (st_.speedCmS asked; the wheels' commands).
  // Where both wheels are on one segment of the model the mean of their speeds is the speed at
  // their mean command, the forward part the mixer kept, and that is the speed asked for unless
  // the mixer cut it: no lookup at all on a straight or a gentle arc.
  ENCODERLESS_PLANNER_NOCLONE float wheelsSpeedCmS() const {
    const float l = st_.wheelL, r = st_.wheelR;
    float s = 0.0f;
    if (magnitudeBits(st_.speedCmS) != 0) {
      if (!speed_.sameSegment(l, r)) s = 0.5f * (speed_.speedCmS(l) + speed_.speedCmS(r));
      else s = st_.wheelScaled ? speed_.speedCmS(st_.wheelF) : st_.speedCmS;
    }
    return s;
  }

  // Motors off, nothing rolling.
  void halt() {
    motors_.stop();
    st_.speedCmS = 0.0f;
    st_.lastSpeedCmS = 0.0f;
    st_.wheelsPending = false;
  }

  ENCODERLESS_PLANNER_NOCLONE Status finish() {
    // A drive's heading is where it got to (its field holds its turn rate); the others end at
    // their start plus their change (0 for a straight and a pause).
    st_.targetDeg = st_.seg.kind == SegmentKind::Drive ? st_.currentTarget : st_.targetDeg + st_.seg.headingDeltaDeg;
    st_.running = false;
    Segment next;
    const bool more = peek(next);
    // Keep rolling into a following distance segment the same way round; otherwise stop.
    st_.carry = more && isPath(st_.seg.kind) && isPath(next.kind) &&
                backward(st_.seg.distanceCm) == backward(next.distanceCm);
    st_.carryCm = absOf(st_.seg.distanceCm);  // (used only when carrying)
    if (!st_.carry) halt();
    st_.status = more ? Status::Busy : Status::Ok;
    if (more) prepare();
    return st_.status;
  }

  Status fail(Status why) {
    stop();
    st_.status = why;
    return why;
  }

  // Everything that changes while running: plain data, so the constructor zeroes it in one go
  // (on AVR, member-by-member initialisation costs 4 bytes of flash per byte of state).
  struct State {
    Segment seg;
    uint32_t lastUs, segStartUs;
    uint32_t limitUs;  // see update()
    float holdS;       // s
    // targetDeg: the heading target when idle, and a running segment's start
    float targetDeg, currentTarget, lastYaw, rateDps;  // deg, deg/s
    float headingRate;  // heading target change: deg per cm of a path, deg/s of a drive
    float doneCm, speedCmS, lastSpeedCmS;                        // cm, cm/s
    Status status;
    bool running, begun, lastSaturated, carry, holdSettle;
    bool prepared;  // seg and what prepare() makes of it are the next segment's, not yet started
    float carryCm;  // the ended distance segment's length, when the next one carries on from it
    float preparedYawDps;  // the motors' yaw limit prepare() used
    float wheelL, wheelR, wheelF;  // the last step's wheel commands (rad/s; left as it rolls) and forward part
    bool wheelScaled, wheelsPending;  // the mixer cut the forward part; lastSpeedCmS not made yet
    float halfSpeedSq;  // (the segment's speed)^2 / 2, for the ramp out, cm^2/s^2
    float cacheSpeedCmS, cacheCommandRadS;  // the speed model's command for that speed (0 -> 0)
  };
  State st_;
  Motors& motors_;
  SpeedModel speed_;
  Pid pid_;
  PlannerConfig cfg_;
  Entry q_[kQueueSize];
  uint8_t head_ = 0, count_ = 0;
  uint32_t periodUs_ = 10000;  // firstStepUs(PlannerConfig().controlPeriodS) (a unit test checks)
  float accelS2PerCm_ = 1.0f / 10.0f;  // 1 / accelCmS2 (the default's), for the timeouts: one division less

  // The smallest whole µs count that elapsedS() does not see as shorter than periodS (>= 0): the
  // gate between control steps as one integer comparison, equal to the float one it replaces.
  static uint32_t firstStepUs(float periodS) {
    uint32_t us = secondsToUs(orderedMin(periodS, 4000.0f));
    // Within a few µs of the rounded product: a handful of passes at most.
    while (us > 0 && !orderedLess(elapsedS(us - 1, 0), periodS)) --us;
    while (orderedLess(elapsedS(us, 0), periodS)) ++us;
    return us;
  }
};

}  // namespace encoderless

#endif  // ENCODERLESS_MOTION_PLANNER_H
