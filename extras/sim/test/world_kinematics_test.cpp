// Kinematics of the simulated differential-drive robot against closed-form answers.
#include <doctest/doctest.h>

#include <cmath>

#include "world.h"

using namespace sim;

namespace {

// A robot whose servos are ideal and linear: wheel shaft speed = (1500 - pulse) * 0.01 rad/s
// (left mounted forward, right mirrored), no lag, 1 kHz.
RobotConfig idealRobot() {
  RobotConfig c;
  c.gyroEnabled = false;
  c.leftWheelRadiusCm = c.rightWheelRadiusCm = 3.0;
  c.separationCm = 10.0;
  for (ServoParams* s : {&c.left, &c.right}) {
    s->useTable = false;
    s->deadLowUs = s->deadHighUs = 1500;
    s->slopeLow = s->slopeHigh = 0.01;
    s->satLow = s->satHigh = 100;
    s->shape = ServoShape::Linear;
    s->units = RateUnits::WheelRadS;
    s->lagMs = 0;
  }
  c.left.mount = 1;
  c.right.mount = -1;
  return c;
}

}  // namespace

TEST_CASE("both wheels at the same speed drive a straight line at r*w") {
  World w(idealRobot(), 7);
  w.servoWrite(Side::Left, 1400);   // left forward 1.0 rad/s
  w.servoWrite(Side::Right, 1600);  // right (mirrored) forward 1.0 rad/s
  w.advanceTo(2000000);             // the first frame starts at t = 0
  CHECK(w.pose().xCm == doctest::Approx(2.0 * 3.0).epsilon(1e-9));
  CHECK(std::fabs(w.pose().yCm) < 1e-9);
  CHECK(std::fabs(w.pose().headingRad) < 1e-12);
  CHECK(w.linearSpeedCmS() == doctest::Approx(3.0));
}

TEST_CASE("pivot about one stopped wheel: yaw rate = v / d, and the stopped wheel stays put") {
  World w(idealRobot(), 7);
  w.servoWrite(Side::Right, 1600);  // right wheel forward at 3 cm/s, left detached
  w.advanceTo(1000000);
  const double v = 3.0, d = 10.0;
  CHECK(w.yawRateRadS() == doctest::Approx(v / d));  // CCW: the right wheel goes round the left
  // The left wheel's contact point (axle centre + d/2 to the left) has not moved.
  const Pose p = w.pose();
  const double lx = p.xCm - std::sin(p.headingRad) * d / 2, ly = p.yCm + std::cos(p.headingRad) * d / 2;
  CHECK(lx == doctest::Approx(0.0).epsilon(1e-9));
  CHECK(ly == doctest::Approx(d / 2).epsilon(1e-9));
  CHECK(p.headingRad == doctest::Approx(v / d * 1.0).epsilon(1e-9));  // moving since the frame at t = 0
}

TEST_CASE("a full circle in place returns to the start pose exactly") {
  World w(idealRobot(), 7);
  w.servoWrite(Side::Left, 1600);   // left backward 1 rad/s
  w.servoWrite(Side::Right, 1600);  // right forward 1 rad/s
  // yaw rate = 2 * 3 / 10 = 0.6 rad/s: one turn in 2*pi/0.6 s = 10.472 s
  w.advanceTo(10472000);
  CHECK(std::fabs(w.pose().xCm) < 1e-9);
  CHECK(std::fabs(w.pose().yCm) < 1e-9);
  CHECK(w.pose().headingRad == doctest::Approx(2 * kPi).epsilon(1e-4));
}

TEST_CASE("an arc follows the circle of radius v/w") {
  World w(idealRobot(), 7);
  w.servoWrite(Side::Left, 1450);   // left forward 0.5 rad/s -> 1.5 cm/s
  w.servoWrite(Side::Right, 1650);  // right forward 1.5 rad/s -> 4.5 cm/s
  const double v = 3.0, om = 0.3, R = v / om;
  w.advanceTo(5000000);
  const Pose p = w.pose();
  const double th = om * 5.0;
  CHECK(p.xCm == doctest::Approx(R * std::sin(th)).epsilon(1e-6));
  CHECK(p.yCm == doctest::Approx(R * (1 - std::cos(th))).epsilon(1e-6));
}

TEST_CASE("a new pulse width takes effect at the next 20 ms frame; no pulses = stopped") {
  World w(idealRobot(), 7);
  w.advanceTo(5000);
  w.servoWrite(Side::Left, 1400);
  w.advanceTo(20000);  // steps up to [19, 20) ms: still the frame of t = 0
  CHECK(w.servo(Side::Left).wheelRadS() == 0.0);
  w.advanceTo(21000);  // the step [20, 21) ms starts with the new frame
  CHECK(w.servo(Side::Left).wheelRadS() == doctest::Approx(1.0));
  w.servoStop(Side::Left);
  w.advanceTo(40000);
  CHECK(w.servo(Side::Left).wheelRadS() == doctest::Approx(1.0));
  w.advanceTo(41000);
  CHECK(w.servo(Side::Left).wheelRadS() == 0.0);
}

TEST_CASE("surface speed factor and forward/backward asymmetry scale the linear speed only") {
  RobotConfig c = idealRobot();
  c.surface.speedFactor = 0.9;
  c.surface.forwardFactor = 0.95;
  c.surface.backwardFactor = 1.05;
  World w(c, 7);
  w.servoWrite(Side::Left, 1400);
  w.servoWrite(Side::Right, 1600);
  w.advanceTo(100000);
  CHECK(w.linearSpeedCmS() == doctest::Approx(3.0 * 0.9 * 0.95));
  w.servoWrite(Side::Left, 1600);
  w.servoWrite(Side::Right, 1400);
  w.advanceTo(200000);
  CHECK(w.linearSpeedCmS() == doctest::Approx(-3.0 * 0.9 * 1.05));
  CHECK(w.yawRateRadS() == doctest::Approx(0.0));
}

TEST_CASE("a wall blocks the body; backing away is allowed") {
  World w(idealRobot(), 7);
  w.addWall({20, -50}, {20, 50});
  w.servoWrite(Side::Left, 1400);
  w.servoWrite(Side::Right, 1600);
  w.advanceTo(10000000);  // 3 cm/s for 10 s would reach x = 30
  CHECK(w.pose().xCm < 20 - w.robot().bodyRadiusCm + 0.1);
  CHECK(w.pose().xCm > 20 - w.robot().bodyRadiusCm - 0.1);
  CHECK(w.blockedSteps() > 0);
  const double x = w.pose().xCm;
  w.servoWrite(Side::Left, 1600);
  w.servoWrite(Side::Right, 1400);
  w.advanceTo(11000000);
  CHECK(w.pose().xCm < x - 2.0);
}

TEST_CASE("caster swivel: reversing the direction kicks the heading by the configured angle") {
  RobotConfig c = idealRobot();
  c.casterFlipDeg = 8;
  World w(c, 11);
  w.servoWrite(Side::Left, 1400);
  w.servoWrite(Side::Right, 1600);
  w.advanceTo(1000000);
  CHECK(std::fabs(w.pose().headingRad) < 1e-12);  // no reversal yet
  w.servoWrite(Side::Left, 1600);
  w.servoWrite(Side::Right, 1400);
  w.advanceTo(2000000);
  CHECK(std::fabs(radToDeg(w.pose().headingRad)) == doctest::Approx(8.0).epsilon(1e-6));
}

TEST_CASE("slip: a random, zero-mean wheel speed error of the configured size") {
  RobotConfig c = idealRobot();
  c.surface.slip = 0.02;
  c.surface.slipTimeS = 0.2;
  World w(c, 5);
  w.servoWrite(Side::Left, 1400);
  w.servoWrite(Side::Right, 1600);
  double s = 0, ss = 0;
  int n = 0;
  for (uint64_t t = 100000; t <= 200000000; t += 100000, ++n) {
    w.advanceTo(t);
    const double e = w.wheelGroundSpeedCmS(Side::Left) / 3.0 - 1.0;
    s += e;
    ss += e * e;
  }
  const double mean = s / n, sd = std::sqrt(ss / n - mean * mean);
  CHECK(std::fabs(mean) < 0.003);
  CHECK(sd == doctest::Approx(0.02).epsilon(0.15));
}
