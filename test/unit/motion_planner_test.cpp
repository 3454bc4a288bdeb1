// The planner against a toy plant: wheels that deliver what the mixer asks after a first-order lag,
// on exact kinematics. The physical robot is tested in test/behaviour/motion_*_test.cpp.
#include "doctest_el.h"
#include <initializer_list>
#include <math.h>

#include "encoderless/motion/motion.h"

using namespace encoderless;

namespace {

// Motors + plant: forward wheel rate (rad/s) -> cm/s by `cmPerRad`, yaw rate as asked (limited),
// both through a first-order lag; integrates the pose exactly.
struct ToyRobot {
  float cmPerRad = 9.0f;
  float maxYawDps = 120.0f;
  float lagS = 0.08f;
  float yawGain = 1.0f;  // the yaw rate the robot gives for the one asked (below 1: weak motors)
  bool wheelsBlocked = false;
  float cmdSpeed = 0, cmdYaw = 0, speed = 0, yawRate = 0;
  double x = 0, y = 0, yawDeg = 0, pathCm = 0;
  int stops = 0, drives = 0;

  MixResult drive(float forwardRadS, float yawRateDps) {
    ++drives;
    MixResult m = {0, 0, forwardRadS, yawRateDps, 1.0f, false, false, true};
    if (yawRateDps > maxYawDps) m.yawRateDps = maxYawDps, m.yawSaturated = true;
    if (yawRateDps < -maxYawDps) m.yawRateDps = -maxYawDps, m.yawSaturated = true;
    // the two contributions, as the Mixer forms them: left = y - c, right = y + c
    const float y = 0.5f * degToRad(m.yawRateDps);
    m.leftRadS = y - forwardRadS;
    m.rightRadS = y + forwardRadS;
    cmdSpeed = forwardRadS * cmPerRad;
    cmdYaw = m.yawRateDps;
    return m;
  }
  void stop() {
    cmdSpeed = 0;
    cmdYaw = 0;
    ++stops;
  }
  float maxYawRateDps() const { return maxYawDps; }
  void step(double dt) {
    const double a = dt / (lagS + dt);
    speed += float((cmdSpeed - speed) * a);
    yawRate += float((cmdYaw * yawGain - yawRate) * a);
    if (wheelsBlocked) speed = yawRate = 0;
    yawDeg += yawRate * dt;
    const double h = yawDeg * 3.14159265358979 / 180.0;
    x += speed * cos(h) * dt;
    y += speed * sin(h) * dt;
    pathCm += fabs(speed) * dt;
  }
};

struct Rig {
  ToyRobot robot;
  MotionPlanner<ToyRobot> planner{robot};
  uint32_t now = 1000;
  Rig() {
    planner.setSpeedModel(SpeedModel::ideal(robot.cmPerRad));
    planner.setHeadingGains(PidGains{6.0f, 2.0f, 0.2f});
    planner.begin(now, 0.0f);
  }
  // Run until idle or `maxS` simulated seconds; returns the planner's final status.
  Status run(double maxS, uint32_t stepUs = 5000) {
    Status s = Status::Busy;
    for (double t = 0; t < maxS; t += stepUs * 1e-6) {
      robot.step(stepUs * 1e-6);
      now += stepUs;
      s = planner.update(now, float(robot.yawDeg));
      if (s != Status::Busy) break;
    }
    // let the wheels spin down after the last stop
    for (int i = 0; i < 200; ++i) robot.step(0.005);
    return s;
  }
};

}  // namespace

TEST_CASE("speed model interpolates through the origin and inverts") {
  SpeedModel m;
  CHECK_FALSE(m.valid());
  CHECK(m.addPoint(false, 0.7f, 6.2f) == Status::Ok);
  CHECK(m.addPoint(false, 0.2f, 1.9f) == Status::Ok);  // out of order is fine
  CHECK(m.addPoint(true, 0.5f, 5.0f) == Status::Ok);
  CHECK(m.addPoint(true, -1.0f, 5.0f) == Status::InvalidArgument);
  REQUIRE(m.valid());
  CHECK(m.speedCmS(0.1f) == doctest::Approx(0.95f));            // origin to first point
  CHECK(m.speedCmS(0.45f) == doctest::Approx(1.9f + 4.3f / 2));  // between points
  CHECK(m.speedCmS(1.2f) == doctest::Approx(6.2f + 4.3f));       // last slope continues
  CHECK(m.speedCmS(-0.25f) == doctest::Approx(-2.5f));           // backward table
  for (float v : {0.5f, 3.0f, 6.0f, -4.0f}) CHECK(m.speedCmS(m.commandRadS(v)) == doctest::Approx(v));
}

TEST_CASE("speed model: kept slopes give the interpolation's values, odd shapes too") {
  // The slopes are kept per segment when points are added; the lookups must be the plain
  // interpolation (rounding apart), also for points added out of order, duplicates, falling speeds.
  SpeedModel m;
  const float fc[] = {0.6f, 0.17f, 0.35f, 0.9f, 0.9f}, fv[] = {5.6f, 1.5f, 3.4f, 7.9f, 8.4f};
  const float bc[] = {0.3f, 0.8f, 0.55f}, bv[] = {2.9f, 6.1f, 6.6f};  // backward: speeds fall at the end
  for (int i = 0; i < 5; ++i) REQUIRE(m.addPoint(false, fc[i], fv[i]) == Status::Ok);
  for (int i = 0; i < 3; ++i) REQUIRE(m.addPoint(true, bc[i], bv[i]) == Status::Ok);
  auto plain = [](const float* xs, const float* ys, int n, float ax) {  // sorted points, origin first
    float x0 = 0.0f, y0 = 0.0f;
    int i = 0;
    for (; i < n - 1 && xs[i] < ax; ++i) x0 = xs[i], y0 = ys[i];
    return xs[i] - x0 > 0.0f ? y0 + (ys[i] - y0) * (ax - x0) / (xs[i] - x0) : ys[i];
  };
  const float sfc[] = {0.17f, 0.35f, 0.6f, 0.9f, 0.9f}, sfv[] = {1.5f, 3.4f, 5.6f, 7.9f, 8.4f};
  const float sbc[] = {0.3f, 0.55f, 0.8f}, sbv[] = {2.9f, 6.6f, 6.1f};
  for (float c = 0.01f; c < 1.3f; c += 0.013f) {
    CHECK(m.speedCmS(c) == doctest::Approx(plain(sfc, sfv, 5, c)).epsilon(1e-6));
    CHECK(m.speedCmS(-c) == doctest::Approx(-plain(sbc, sbv, 3, c)).epsilon(1e-6));
  }
  for (float v = 0.05f; v < 9.0f; v += 0.07f) CHECK(m.commandRadS(v) == doctest::Approx(plain(sfv, sfc, 5, v)).epsilon(1e-6));
}

TEST_CASE("speed model: one rising segment means the mean speed is the speed of the mean command") {
  SpeedModel m;
  m.addPoint(false, 0.2f, 1.6f);
  m.addPoint(false, 0.5f, 4.9f);
  m.addPoint(true, 0.4f, 3.5f);
  m.addPoint(true, 0.8f, 3.5f);  // backward: a flat segment
  CHECK(m.sameSegment(0.05f, 0.19f));
  CHECK(m.sameSegment(0.21f, 0.49f));
  CHECK(m.sameSegment(0.6f, 0.9f));  // past the last point: its segment continues
  CHECK_FALSE(m.sameSegment(0.19f, 0.21f));
  CHECK_FALSE(m.sameSegment(0.1f, -0.1f));
  CHECK(m.sameSegment(-0.1f, -0.3f));
  CHECK_FALSE(m.sameSegment(-0.5f, -0.7f));  // flat: the inverse would not give the speed back
  CHECK_FALSE(SpeedModel().sameSegment(0.1f, 0.2f));
  for (float a = 0.21f; a < 0.5f; a += 0.02f)
    for (float b = a; b < 0.5f; b += 0.03f) {
      REQUIRE(m.sameSegment(a, b));
      CHECK(0.5f * (m.speedCmS(a) + m.speedCmS(b)) == doctest::Approx(m.speedCmS(0.5f * (a + b))).epsilon(1e-6));
      const float v = m.speedCmS(0.5f * (a + b));
      CHECK(m.speedCmS(m.commandRadS(v)) == doctest::Approx(v).epsilon(1e-6));
    }
}

TEST_CASE("a straight line ends at its length, ramps included, and holds the heading") {
  for (float cm : {5.0f, 30.0f, -20.0f}) {
    Rig r;
    REQUIRE(r.planner.straight(cm, 5.0f) == Status::Ok);
    CHECK(r.run(30) == Status::Ok);
    CHECK(r.planner.isDone());
    CHECK(r.robot.x == doctest::Approx(cm).epsilon(0.02));
    CHECK(fabs(r.robot.y) < 0.05);
  }
}

TEST_CASE("distance segments the same way round roll on; a reversal stops in between") {
  Rig same;
  REQUIRE(same.planner.straight(10.0f, 5.0f) == Status::Ok);
  REQUIRE(same.planner.straight(10.0f, 5.0f) == Status::Ok);
  const int stops0 = same.robot.stops;
  CHECK(same.run(30) == Status::Ok);
  CHECK(same.robot.x == doctest::Approx(20.0).epsilon(0.02));
  CHECK(same.robot.stops == stops0 + 1);  // only at the very end

  Rig back;
  REQUIRE(back.planner.straight(10.0f, 5.0f) == Status::Ok);
  REQUIRE(back.planner.straight(-10.0f, 5.0f) == Status::Ok);
  const int stops1 = back.robot.stops;
  CHECK(back.run(30) == Status::Ok);
  CHECK(fabs(back.robot.x) < 0.2);
  CHECK(back.robot.pathCm == doctest::Approx(20.0).epsilon(0.02));
  CHECK(back.robot.stops == stops1 + 2);  // at the reversal and at the end
}

TEST_CASE("stop() keeps the heading a drive had reached; the next turn is relative to it") {
  Rig r;
  REQUIRE(r.planner.drive(0.0f, 30.0f) == Status::Ok);
  for (int i = 0; i < 200; ++i) {  // 1 s at 30 deg/s
    r.robot.step(0.005);
    r.now += 5000;
    r.planner.update(r.now, float(r.robot.yawDeg));
  }
  r.planner.stop();
  CHECK(r.planner.targetHeadingDeg() == doctest::Approx(30.0f).epsilon(0.02));
  REQUIRE(r.planner.turn(60.0f) == Status::Ok);
  CHECK(r.run(10) == Status::Ok);
  CHECK(r.robot.yawDeg == doctest::Approx(90.0).epsilon(0.02));
}

TEST_CASE("turns are absolute: four 90 degree turns end at 360 and a square closes") {
  Rig r;
  REQUIRE(r.planner.square(30.0f, 5.0f) == Status::Ok);
  CHECK(r.planner.queued() == 8);
  CHECK(r.run(120) == Status::Ok);
  CHECK(r.robot.yawDeg == doctest::Approx(360.0).epsilon(0.005));
  CHECK(hypot(r.robot.x, r.robot.y) < 1.0);
  CHECK(r.planner.targetHeadingDeg() == doctest::Approx(360.0f));
}

TEST_CASE("turns go the commanded way round, however large") {
  for (float deg : {270.0f, -200.0f, 360.0f, 180.0f}) {
    CAPTURE(deg);
    Rig r;
    double minYaw = 0, maxYaw = 0;
    REQUIRE(r.planner.turn(deg) == Status::Ok);
    Status s = Status::Busy;
    for (int i = 0; i < 6000 && s == Status::Busy; ++i) {
      r.robot.step(0.005);
      r.now += 5000;
      s = r.planner.update(r.now, float(r.robot.yawDeg));
      minYaw = fmin(minYaw, r.robot.yawDeg);
      maxYaw = fmax(maxYaw, r.robot.yawDeg);
    }
    CHECK(s == Status::Ok);
    CHECK(r.robot.yawDeg == doctest::Approx(deg).epsilon(0.01));
    // never set off the other way round
    if (deg > 0) CHECK(minYaw > -2.0);
    else CHECK(maxYaw < 2.0);
  }
}

TEST_CASE("a circle is one 360 degree arc over pi*D") {
  Rig r;
  REQUIRE(r.planner.circle(30.0f, 5.0f) == Status::Ok);
  double maxY = 0;
  Status s = Status::Busy;
  for (int i = 0; i < 20000 && s == Status::Busy; ++i) {
    r.robot.step(0.005);
    r.now += 5000;
    s = r.planner.update(r.now, float(r.robot.yawDeg));
    if (r.robot.y > maxY) maxY = r.robot.y;
  }
  CHECK(s == Status::Ok);
  CHECK(maxY == doctest::Approx(30.0).epsilon(0.03));  // the far side of the circle
  CHECK(r.robot.pathCm == doctest::Approx(3.14159 * 30).epsilon(0.02));
}

TEST_CASE("a turn that cannot rotate ends as Stalled, quickly, with the motors stopped") {
  Rig r;
  r.robot.wheelsBlocked = true;
  REQUIRE(r.planner.turn(90.0f) == Status::Ok);
  REQUIRE(r.planner.straight(10.0f) == Status::Ok);
  const uint32_t t0 = r.now;
  CHECK(r.run(30) == Status::Stalled);
  CHECK(elapsedS(r.now, t0) < 2.0f);
  CHECK(r.planner.isDone());  // the rest of the queue is dropped
  CHECK(r.robot.cmdSpeed == 0.0f);
  CHECK(r.planner.status() == Status::Stalled);
  // a new command clears the failure
  CHECK(r.planner.turn(0.0f) == Status::Ok);
  r.robot.wheelsBlocked = false;
  CHECK(r.run(10) == Status::Ok);
}

TEST_CASE("a segment that cannot progress times out instead of hanging") {
  Rig r;
  r.planner.setSpeedModel(SpeedModel());  // no speed model: the distance never grows
  REQUIRE(r.planner.straight(10.0f, 5.0f) == Status::Ok);
  const uint32_t t0 = r.now;
  CHECK(r.run(60) == Status::Timeout);
  const float expected = 2.0f * (10.0f / 5.0f + 5.0f / 10.0f) + 3.0f;
  CHECK(elapsedS(r.now, t0) == doctest::Approx(expected).epsilon(0.02));
}

TEST_CASE("a timeout counts the configured acceleration's ramp") {
  Rig r;
  PlannerConfig c;
  c.accelCmS2 = 1.25f;  // a slow ramp: 4 s of the expected time
  r.planner.setConfig(c);
  r.planner.setSpeedModel(SpeedModel());  // no speed model: the distance never grows
  REQUIRE(r.planner.straight(10.0f, 5.0f) == Status::Ok);
  const uint32_t t0 = r.now;
  CHECK(r.run(60) == Status::Timeout);
  const float expected = 2.0f * (10.0f / 5.0f + 5.0f / 1.25f) + 3.0f;
  CHECK(elapsedS(r.now, t0) == doctest::Approx(expected).epsilon(0.02));
}

TEST_CASE("drive runs until stop, and the queue refuses overflow") {
  Rig r;
  REQUIRE(r.planner.drive(4.0f, 10.0f) == Status::Ok);
  for (int i = 0; i < 400; ++i) {
    r.robot.step(0.005);
    r.now += 5000;
    CHECK(r.planner.update(r.now, float(r.robot.yawDeg)) == Status::Busy);
  }
  CHECK(r.robot.yawDeg == doctest::Approx(20.0).epsilon(0.1));
  r.planner.stop();
  CHECK(r.planner.isDone());
  CHECK(r.planner.update(r.now + 5000, float(r.robot.yawDeg)) == Status::Ok);
  for (uint8_t i = 0; i < MotionPlanner<ToyRobot>::kQueueSize; ++i) CHECK(r.planner.turn(1.0f) == Status::Ok);
  CHECK(r.planner.turn(1.0f) == Status::QueueFull);
  CHECK(r.planner.straight(NAN) == Status::InvalidArgument);
}

TEST_CASE("a loop faster than the control period gets commands at that period, distance still exact") {
  Rig r;
  REQUIRE(r.planner.config().controlPeriodS == doctest::Approx(0.01f));
  REQUIRE(r.planner.straight(20.0f, 5.0f) == Status::Ok);
  const int drives0 = r.robot.drives;
  double t = 0;
  Status s = Status::Busy;
  while (s == Status::Busy && t < 30) {  // 0.5 ms loop
    r.robot.step(0.0005);
    r.now += 500;
    t += 0.0005;
    s = r.planner.update(r.now, float(r.robot.yawDeg));
  }
  CHECK(s == Status::Ok);
  const double perS = (r.robot.drives - drives0) / t;
  CHECK(perS > 90.0);
  CHECK(perS < 101.0);
  for (int i = 0; i < 2000; ++i) r.robot.step(0.0005);
  CHECK(r.robot.x == doctest::Approx(20.0).epsilon(0.02));
}

TEST_CASE("time wraps harmlessly mid-motion") {
  Rig r;
  r.now = 0xFFFFFFFFu - 2000000u;  // 2 s before the micros() wrap
  r.planner.begin(r.now, 0.0f);
  REQUIRE(r.planner.straight(20.0f, 5.0f) == Status::Ok);
  CHECK(r.run(30) == Status::Ok);
  CHECK(r.robot.x == doctest::Approx(20.0).epsilon(0.02));
}

TEST_CASE("a square is one queued command: its segments are made as it runs, and a command after it waits") {
  Rig r;
  REQUIRE(r.planner.square(-10.0f, 5.0f) == Status::Ok);  // right turns
  REQUIRE(r.planner.turn(45.0f) == Status::Ok);
  CHECK(r.planner.queued() == 9);
  int straights = 0, turns = 0;  // segments started, seen as queued() going down
  uint8_t waiting = r.planner.queued();
  Status s = Status::Busy;
  for (int i = 0; i < 40000 && s == Status::Busy; ++i) {
    r.robot.step(0.005);
    r.now += 5000;
    s = r.planner.update(r.now, float(r.robot.yawDeg));
    if (r.planner.queued() == waiting) continue;
    CHECK(r.planner.queued() == waiting - 1);
    waiting = r.planner.queued();
    const SegmentKind k = r.planner.currentSegment();
    if (straights + turns == 0) CHECK(k == SegmentKind::Straight);  // a side first
    if (straights + turns == 1) CHECK(r.planner.targetHeadingDeg() == doctest::Approx(-90.0f));
    if (k == SegmentKind::Straight) ++straights;
    if (k == SegmentKind::Turn) ++turns;
  }
  CHECK(s == Status::Ok);
  CHECK(straights == 4);
  CHECK(turns == 5);
  CHECK(r.robot.yawDeg == doctest::Approx(-360.0 + 45.0).epsilon(0.01));
  CHECK(hypot(r.robot.x, r.robot.y) < 0.5);
  CHECK(r.planner.queued() == 0);
}

TEST_CASE("control steps come once a whole period has passed, to the us, as elapsedS() counts it; stepDue() says when") {
  struct Case {
    float periodS;
    bool viaSetConfig;
  };
  for (const Case& c : {Case{0.01f, false}, Case{0.01f, true}, Case{0.0123f, true}, Case{0.005f, true}, Case{0.0f, true}}) {
    CAPTURE(c.periodS);
    Rig r;
    if (c.viaSetConfig) {
      PlannerConfig pc;
      pc.controlPeriodS = c.periodS;
      r.planner.setConfig(pc);
    }
    REQUIRE(r.planner.config().controlPeriodS == c.periodS);
    uint32_t first = 0;  // the first us count that elapsedS() does not see as shorter than the period
    while (elapsedS(first, 0) < c.periodS) ++first;
    REQUIRE(r.planner.straight(20.0f, 5.0f) == Status::Ok);
    const uint32_t t0 = r.now;  // the Rig began the planner here
    const int drives0 = r.robot.drives;
    if (first > 0) {
      CHECK_FALSE(r.planner.stepDue(t0 + first - 1));
      CHECK(r.planner.update(t0 + first - 1, 0.0f) == Status::Busy);
      CHECK(r.robot.drives == drives0);
    }
    CHECK(r.planner.stepDue(t0 + first));
    CHECK(r.planner.update(t0 + first, 0.0f) == Status::Busy);
    CHECK(r.robot.drives == drives0 + 1);
    CHECK(r.planner.stepDue(t0 + 2 * first));
    if (first > 0) CHECK_FALSE(r.planner.stepDue(t0 + 2 * first - 1));
  }
}

TEST_CASE("a new speed model takes effect at the next step, also at cruise speed") {
  Rig r;
  REQUIRE(r.planner.straight(100.0f, 5.0f) == Status::Ok);
  for (int i = 0; i < 200; ++i) {  // 1 s: at cruise, the same command at every step
    r.robot.step(0.005);
    r.now += 5000;
    REQUIRE(r.planner.update(r.now, float(r.robot.yawDeg)) == Status::Busy);
  }
  CHECK(r.robot.cmdSpeed / r.robot.cmPerRad == doctest::Approx(5.0f / 9.0f));
  r.planner.setSpeedModel(SpeedModel::ideal(4.5f));
  r.now += 10000;
  REQUIRE(r.planner.update(r.now, float(r.robot.yawDeg)) == Status::Busy);
  CHECK(r.robot.cmdSpeed / r.robot.cmPerRad == doctest::Approx(5.0f / 4.5f));
}

TEST_CASE("an in-place turn covers no distance, whatever the two directions' speeds") {
  Rig r;
  SpeedModel m;  // backward slower than forward: the wheels' mean speed would not be 0
  REQUIRE(m.addPoint(false, 1.0f, 9.0f) == Status::Ok);
  REQUIRE(m.addPoint(true, 1.0f, 7.0f) == Status::Ok);
  r.planner.setSpeedModel(m);
  REQUIRE(r.planner.turn(90.0f) == Status::Ok);
  int turning = 0;
  Status s = Status::Busy;
  for (int i = 0; i < 4000 && s == Status::Busy; ++i) {
    r.robot.step(0.005);
    r.now += 5000;
    s = r.planner.update(r.now, float(r.robot.yawDeg));
    if (r.planner.currentSegment() != SegmentKind::Turn) continue;
    ++turning;
    CHECK(r.planner.commandedSpeedCmS() == 0.0f);
    CHECK(r.planner.segmentDistanceCm() == 0.0f);
  }
  CHECK(s == Status::Ok);
  CHECK(turning > 50);
  CHECK(r.robot.yawDeg == doctest::Approx(90.0).epsilon(0.02));
}

TEST_CASE("a square's sides and its turns each time out on their own limit") {
  {  // no speed model: a side's distance never grows
    Rig r;
    r.planner.setSpeedModel(SpeedModel());
    REQUIRE(r.planner.square(10.0f, 5.0f) == Status::Ok);
    const uint32_t t0 = r.now;
    CHECK(r.run(60) == Status::Timeout);
    const float expected = 2.0f * (10.0f / 5.0f + 5.0f / 10.0f) + 3.0f;
    CHECK(elapsedS(r.now, t0) == doctest::Approx(expected).epsilon(0.02));
  }
  {  // the robot turns at a twentieth of the rate asked: slowly, not stalled
    Rig r;
    r.robot.yawGain = 0.05f;
    REQUIRE(r.planner.square(10.0f, 5.0f) == Status::Ok);
    uint32_t turnStart = 0;
    bool turning = false;
    Status s = Status::Busy;
    for (int i = 0; i < 20000 && s == Status::Busy; ++i) {
      r.robot.step(0.005);
      r.now += 5000;
      s = r.planner.update(r.now, float(r.robot.yawDeg));
      if (!turning && r.planner.currentSegment() == SegmentKind::Turn) {
        turning = true;
        turnStart = r.now;
      }
    }
    CHECK(s == Status::Timeout);
    REQUIRE(turning);
    CHECK(r.robot.x == doctest::Approx(10.0).epsilon(0.03));  // the first side was driven
    // half the toy's 120 deg/s limit for 90 deg, plus a second to settle; factor 2, margin 3 s
    const float expected = 2.0f * (90.0f / 60.0f + 1.0f) + 3.0f;
    CHECK(elapsedS(r.now, turnStart) == doctest::Approx(expected).epsilon(0.02));
  }
}

TEST_CASE("the measured yaw rate is the first-order low-pass r + (dYaw - r dt) / (tau + dt)") {
  // step() writes it as (r tau + dYaw) / (tau + dt); the two must agree (rounding apart) over
  // irregular steps, with the default time constant and with none.
  for (float tau : {0.05f, -1.0f}) {
    ToyRobot robot;
    MotionPlanner<ToyRobot> p(robot);
    PlannerConfig c;
    c.rateFilterS = tau;
    c.controlPeriodS = 0.0f;  // a step at every update
    p.setConfig(c);
    uint32_t now = 1000;
    float yaw = 0.0f, r = 0.0f;
    p.begin(now, yaw);
    const float t = tau > 0.0f ? tau : 0.0f;
    for (int i = 0; i < 300; ++i) {
      const uint32_t dtUs = 4000u + uint32_t(i % 7) * 1500u;
      now += dtUs;
      const float before = yaw;
      yaw += 0.3f * float(i % 11) - 1.1f;
      const float dYaw = yaw - before;  // the difference the planner sees
      p.update(now, yaw);
      const float dt = float(dtUs) * 1e-6f;
      r += (dYaw - r * dt) / (t + dt);
      REQUIRE(p.yawRateDps() == doctest::Approx(r).epsilon(1e-5).scale(1.0));
    }
  }
}

TEST_CASE("the next segment is made in the step that ends the last one and starts, the same, at the next step") {
  // Two rigs drive the same queue; in one, every step that ends a segment is followed by
  // setConfig(config()), which drops what that step made, so the next segment is made at its own
  // first step instead, as it was before. The commands must agree to the bit.
  Rig a, b;
  for (Rig* r : {&a, &b}) {
    REQUIRE(r->planner.square(10.0f, 5.0f) == Status::Ok);
    REQUIRE(r->planner.arc(8.0f, 45.0f, 4.0f) == Status::Ok);
    REQUIRE(r->planner.drive(3.0f, 10.0f, 1.0f) == Status::Ok);
  }
  int gaps = 0;
  bool inGap = false;
  uint8_t queuedBefore = b.planner.queued();
  float distanceBefore = 0.0f;
  Status sa = Status::Busy, sb = Status::Busy;
  for (int i = 0; i < 20000 && (sa == Status::Busy || sb == Status::Busy); ++i) {
    for (Rig* r : {&a, &b}) {
      r->robot.step(0.005);
      r->now += 5000;
    }
    sa = a.planner.update(a.now, float(a.robot.yawDeg));
    sb = b.planner.update(b.now, float(b.robot.yawDeg));
    REQUIRE(sa == sb);
    REQUIRE(floatBits(a.robot.cmdSpeed) == floatBits(b.robot.cmdSpeed));
    REQUIRE(floatBits(a.robot.cmdYaw) == floatBits(b.robot.cmdYaw));
    REQUIRE(a.planner.queued() == b.planner.queued());
    if (b.planner.currentSegment() == SegmentKind::None && !b.planner.isDone()) {
      // Between the two steps the planner shows what it did before: the next segment still
      // queued, the ended one's distance.
      if (!inGap) ++gaps;
      inGap = true;
      CHECK(b.planner.queued() == queuedBefore);
      CHECK(b.planner.segmentDistanceCm() >= distanceBefore);
      b.planner.setConfig(b.planner.config());
    } else {
      inGap = false;
    }
    queuedBefore = b.planner.queued();
    distanceBefore = b.planner.segmentDistanceCm();
  }
  CHECK(sa == Status::Ok);
  CHECK(gaps == 10);  // before the first step, and the ends of the 9 segments with a next one
  CHECK(a.robot.x == b.robot.x);
  CHECK(a.robot.yawDeg == b.robot.yawDeg);

  // A config set between the two steps times the next segment: a slow turn after a pause times
  // out on the new timeout factor (1: 90 deg at half the toy's 120 deg/s, a second to settle, the
  // 3 s margin), not the old one (2).
  Rig r;
  r.robot.yawGain = 0.05f;
  REQUIRE(r.planner.pause(0.05f) == Status::Ok);
  REQUIRE(r.planner.turn(90.0f) == Status::Ok);
  uint32_t turnStart = 0;
  Status s = Status::Busy;
  for (int i = 0; i < 20000 && s == Status::Busy; ++i) {
    r.robot.step(0.005);
    r.now += 5000;
    s = r.planner.update(r.now, float(r.robot.yawDeg));
    if (r.planner.currentSegment() == SegmentKind::None && turnStart == 0) {
      PlannerConfig c = r.planner.config();
      c.timeoutFactor = 1.0f;
      r.planner.setConfig(c);
    }
    if (r.planner.currentSegment() == SegmentKind::Turn && turnStart == 0) turnStart = r.now;
  }
  CHECK(s == Status::Timeout);
  REQUIRE(turnStart != 0);
  CHECK(elapsedS(r.now, turnStart) == doctest::Approx(1.0f * (90.0f / 60.0f + 1.0f) + 3.0f).epsilon(0.02));

  // A command given while idle is made when it is given; motors with a new yaw limit before its
  // first step make it again: a slow turn times out on the new limit (60 deg/s: 2 x (90 / 30 + 1)
  // + 3 s), not on the one at the command (120 deg/s: 8 s).
  Rig m;
  m.robot.yawGain = 0.05f;
  REQUIRE(m.planner.turn(90.0f) == Status::Ok);
  m.robot.maxYawDps = 60.0f;
  const uint32_t t0 = m.now;
  CHECK(m.run(60) == Status::Timeout);
  CHECK(elapsedS(m.now, t0) == doctest::Approx(2.0f * (90.0f / 30.0f + 1.0f) + 3.0f).epsilon(0.02));

  // stop() between the two steps: nothing starts.
  Rig q;
  REQUIRE(q.planner.pause(0.05f) == Status::Ok);
  REQUIRE(q.planner.straight(10.0f) == Status::Ok);
  for (int i = 0; i < 100 && q.planner.currentSegment() != SegmentKind::Pause; ++i) {
    q.now += 5000;
    q.planner.update(q.now, 0.0f);
  }
  for (int i = 0; i < 100 && q.planner.currentSegment() != SegmentKind::None; ++i) {
    q.now += 5000;
    q.planner.update(q.now, 0.0f);
  }
  REQUIRE(q.planner.queued() == 1);
  q.planner.stop();
  q.now += 5000;
  CHECK(q.planner.update(q.now, 0.0f) == Status::Ok);
  CHECK(q.planner.currentSegment() == SegmentKind::None);
  CHECK(q.robot.cmdSpeed == 0.0f);
}

TEST_CASE("settle() between the steps changes nothing: the same commands, distances and commanded speeds") {
  // The wheels' speed by the model (what the next step integrates) is made by settle() when a
  // caller has a spare call, else first thing in the next step. A model whose points the ramps
  // and the arc's wheels straddle, so the lookups of both wheels run.
  Rig a, b;
  SpeedModel m;
  REQUIRE(m.addPoint(false, 0.2f, 1.7f) == Status::Ok);
  REQUIRE(m.addPoint(false, 0.45f, 4.2f) == Status::Ok);
  REQUIRE(m.addPoint(false, 0.9f, 8.9f) == Status::Ok);
  REQUIRE(m.addPoint(true, 0.3f, 2.6f) == Status::Ok);
  REQUIRE(m.addPoint(true, 0.8f, 7.6f) == Status::Ok);
  int settled = 0;
  for (Rig* r : {&a, &b}) {
    r->planner.setSpeedModel(m);
    REQUIRE(r->planner.square(12.0f, 4.0f) == Status::Ok);
    REQUIRE(r->planner.arc(15.0f, -60.0f, 6.0f) == Status::Ok);
    REQUIRE(r->planner.straight(-8.0f, 3.0f) == Status::Ok);
  }
  Status sa = Status::Busy, sb = Status::Busy;
  for (int i = 0; i < 40000 && (sa == Status::Busy || sb == Status::Busy); ++i) {
    for (Rig* r : {&a, &b}) {
      r->robot.step(0.0025);
      r->now += 2500;
    }
    sa = a.planner.update(a.now, float(a.robot.yawDeg));
    sb = b.planner.update(b.now, float(b.robot.yawDeg));
    REQUIRE(sa == sb);
    REQUIRE(floatBits(a.robot.cmdSpeed) == floatBits(b.robot.cmdSpeed));
    REQUIRE(floatBits(a.robot.cmdYaw) == floatBits(b.robot.cmdYaw));
    REQUIRE(floatBits(a.planner.segmentDistanceCm()) == floatBits(b.planner.segmentDistanceCm()));
    // the commanded speed reads the same, made or not
    REQUIRE(floatBits(a.planner.commandedSpeedCmS()) == floatBits(b.planner.commandedSpeedCmS()));
    if (!b.planner.stepDue(b.now + 2500)) {
      b.planner.settle();
      ++settled;
    }
    REQUIRE(floatBits(a.planner.commandedSpeedCmS()) == floatBits(b.planner.commandedSpeedCmS()));
  }
  CHECK(sa == Status::Ok);
  CHECK(settled > 1000);
  CHECK(a.robot.x == b.robot.x);
  CHECK(a.robot.pathCm > 50.0);  // it drove (the toy rolls 9 cm per rad, not as this model says)
}
