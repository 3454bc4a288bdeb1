// PID tests in the style of PX4's PIDTest: all zero, limits, convergence on a toy plant, integral
// ramp and clamp, derivative sign, no kick on set-point steps, anti-windup, irregular dt.
#include <doctest/doctest.h>
#include <math.h>

#include "encoderless/control/pid.h"

using namespace encoderless;

TEST_CASE("all zero: zero gains give zero output whatever the error") {
  Pid pid;
  for (int i = 0; i < 50; ++i) CHECK(pid.update(float(i), -float(i), 0.01f) == 0.0f);
  CHECK(pid.iTerm() == 0.0f);
}

TEST_CASE("output limit clamps and is reported") {
  Pid pid({2.0f, 0.0f, 0.0f}, 10.0f);
  CHECK(pid.update(3.0f, 0.0f, 0.01f) == doctest::Approx(6.0f));
  CHECK_FALSE(pid.limited());
  CHECK(pid.update(30.0f, 0.0f, 0.01f) == doctest::Approx(10.0f));
  CHECK(pid.limited());
  CHECK(pid.update(-30.0f, 0.0f, 0.01f) == doctest::Approx(-10.0f));
  CHECK(pid.limited());
}

TEST_CASE("P only drives an integrator plant to the set point") {
  Pid pid({5.0f, 0.0f, 0.0f}, 100.0f);
  float x = 0.0f;
  const float dt = 0.01f;
  for (int i = 0; i < 300; ++i) x += pid.update(20.0f, x, dt) * dt;  // dx/dt = u
  CHECK(x == doctest::Approx(20.0f).epsilon(0.001));
  // and monotonically (first-order loop: no overshoot)
  pid.reset();
  x = 0.0f;
  float maxX = 0.0f;
  for (int i = 0; i < 300; ++i) {
    x += pid.update(20.0f, x, dt) * dt;
    maxX = fmaxf(maxX, x);
  }
  CHECK(maxX <= 20.0f + 1e-4f);
}

TEST_CASE("integral ramps with constant error and stops at its cap") {
  Pid pid({0.0f, 2.0f, 0.0f}, 100.0f);
  pid.setIntegralLimit(5.0f);
  const float dt = 0.02f;
  for (int i = 1; i <= 50; ++i) {  // 1 s of error 1: integral term = ki * t
    pid.update(1.0f, 0.0f, dt);
    if (i == 25) CHECK(pid.iTerm() == doctest::Approx(1.0f));
  }
  CHECK(pid.iTerm() == doctest::Approx(2.0f));
  for (int i = 0; i < 500; ++i) pid.update(1.0f, 0.0f, dt);
  CHECK(pid.iTerm() == doctest::Approx(5.0f));
  CHECK(pid.output() == doctest::Approx(5.0f));
  // negative error brings it back down through zero
  for (int i = 0; i < 500; ++i) pid.update(-1.0f, 0.0f, dt);
  CHECK(pid.iTerm() == doctest::Approx(-5.0f));
}

TEST_CASE("derivative on measurement opposes the measurement's motion") {
  Pid pid({0.0f, 0.0f, 0.5f}, 100.0f);
  CHECK(pid.update(0.0f, 0.0f, 0.01f) == 0.0f);  // first sample: no history, no D
  CHECK(pid.update(0.0f, 0.1f, 0.01f) == doctest::Approx(-5.0f));  // rising by 10/s
  CHECK(pid.update(0.0f, 0.0f, 0.01f) == doctest::Approx(5.0f));   // falling by 10/s
  CHECK(pid.dTerm() == doctest::Approx(5.0f));
}

TEST_CASE("no derivative kick on a set-point step") {
  Pid pid({1.0f, 0.0f, 2.0f}, 1000.0f);
  pid.update(0.0f, 0.0f, 0.01f);
  pid.update(0.0f, 0.0f, 0.01f);
  const float out = pid.update(90.0f, 0.0f, 0.01f);  // target jumps 90
  CHECK(pid.dTerm() == 0.0f);
  CHECK(out == doctest::Approx(90.0f));  // P alone
}

TEST_CASE("saturation of the output stage freezes the integrator; it may still shrink") {
  Pid pid({1.0f, 10.0f, 0.0f}, 1000.0f);
  for (int i = 0; i < 10; ++i) pid.update(1.0f, 0.0f, 0.01f);
  const float before = pid.iTerm();
  CHECK(before == doctest::Approx(1.0f));
  for (int i = 0; i < 10; ++i) pid.update(1.0f, 0.0f, 0.01f, true);  // saturated: no growth
  CHECK(pid.iTerm() == doctest::Approx(before));
  for (int i = 0; i < 5; ++i) pid.update(-1.0f, 0.0f, 0.01f, true);  // shrinking is allowed
  CHECK(pid.iTerm() == doctest::Approx(0.5f));
}

TEST_CASE("its own output limit also stops the integrator winding up") {
  Pid pid({1.0f, 10.0f, 0.0f}, 5.0f);
  for (int i = 0; i < 1000; ++i) pid.update(90.0f, 0.0f, 0.01f);  // P alone saturates
  CHECK(pid.iTerm() == 0.0f);
  // once the error is small the integrator works normally
  for (int i = 0; i < 10; ++i) pid.update(1.0f, 0.0f, 0.01f);
  CHECK(pid.iTerm() == doctest::Approx(1.0f));
}

TEST_CASE("irregular time steps: integral is the sum of e*dt, derivative the true rate") {
  Pid pid({0.0f, 1.0f, 0.0f}, 100.0f);
  const float dts[] = {0.005f, 0.02f, 0.011f, 0.05f, 0.001f, 0.03f};
  float sum = 0.0f;
  for (float dt : dts) {
    pid.update(2.0f, 0.0f, dt);
    sum += 2.0f * dt;
  }
  CHECK(pid.iTerm() == doctest::Approx(sum));

  Pid d({0.0f, 0.0f, 1.0f}, 100.0f);
  float m = 0.0f;
  d.update(0.0f, m, 0.01f);
  for (float dt : dts) {
    m += 3.0f * dt;  // measurement ramps at 3 units/s
    CHECK(d.update(0.0f, m, dt) == doctest::Approx(-3.0f).epsilon(1e-3));
  }
}

TEST_CASE("derivative low-pass smooths a jump and settles to the raw value") {
  Pid pid({0.0f, 0.0f, 1.0f}, 1000.0f);
  pid.setDerivativeFilter(0.05f);
  pid.update(0.0f, 0.0f, 0.01f);
  float m = 0.0f;
  m += 0.1f;
  const float first = pid.update(0.0f, m, 0.01f);  // raw would be -10
  CHECK(first < 0.0f);
  CHECK(first > -10.0f * 0.2f);
  for (int i = 0; i < 100; ++i) {
    m += 0.1f;
    pid.update(0.0f, m, 0.01f);
  }
  CHECK(pid.dTerm() == doctest::Approx(-10.0f).epsilon(1e-3));
}

TEST_CASE("bumpless reset: the next output continues from the given value") {
  Pid pid({2.0f, 1.0f, 0.5f}, 100.0f);
  pid.resetBumpless(30.0f);
  CHECK(pid.update(10.0f, 3.0f, 0.01f) == doctest::Approx(30.0f));
  CHECK(pid.iTerm() == doctest::Approx(30.0f - 2.0f * 7.0f));
  // and it carries on smoothly from there
  const float next = pid.update(10.0f, 3.0f, 0.01f);
  CHECK(fabsf(next - 30.0f) < 0.1f);
  pid.reset();
  CHECK(pid.output() == 0.0f);
  CHECK(pid.iTerm() == 0.0f);
}

TEST_CASE("gain changes do not bump the output (integral kept in output units)") {
  Pid pid({0.0f, 4.0f, 0.0f}, 100.0f);
  for (int i = 0; i < 100; ++i) pid.update(1.0f, 0.0f, 0.01f);
  const float i0 = pid.iTerm();
  CHECK(pid.setGains({0.0f, 1.0f, 0.0f}));
  pid.update(0.0f, 0.0f, 0.01f);
  CHECK(pid.iTerm() == doctest::Approx(i0));
  CHECK_FALSE(pid.setGains({-1.0f, 0.0f, 0.0f}));
  CHECK_FALSE(pid.setGains({NAN, 0.0f, 0.0f}));
  CHECK(pid.gains().ki == 1.0f);
}

TEST_CASE("heading mode wraps the error and the derivative across +-180") {
  Pid pid({1.0f, 0.0f, 0.0f}, 1000.0f);
  CHECK(pid.updateHeading(170.0f, -170.0f, 0.01f) == doctest::Approx(-20.0f));  // turn 20 deg clockwise
  CHECK(pid.updateHeading(-170.0f, 170.0f, 0.01f) == doctest::Approx(20.0f));
  CHECK(pid.updateHeading(720.0f + 10.0f, 5.0f, 0.01f) == doctest::Approx(5.0f));  // continuous yaw
  Pid d({0.0f, 0.0f, 1.0f}, 1000.0f);
  d.updateHeading(0.0f, 179.0f, 0.01f);
  CHECK(d.updateHeading(0.0f, -179.0f, 0.01f) == doctest::Approx(-200.0f));  // moved +2 deg, not -358
}

TEST_CASE("NaN and inf are refused without poisoning the state") {
  Pid pid({1.0f, 1.0f, 1.0f}, 100.0f);
  for (int i = 0; i < 10; ++i) pid.update(1.0f, 0.0f, 0.01f);
  const float i0 = pid.iTerm();
  CHECK(pid.update(NAN, 0.0f, 0.01f) == 0.0f);
  CHECK_FALSE(pid.lastInputValid());
  CHECK(pid.update(1.0f, INFINITY, 0.01f) == 0.0f);
  CHECK(pid.update(1.0f, 0.0f, NAN) == 0.0f);
  CHECK(pid.update(1.0f, 0.0f, -0.01f) == 0.0f);
  CHECK(pid.updateHeading(NAN, 0.0f, 0.01f) == 0.0f);
  CHECK(pid.iTerm() == doctest::Approx(i0));
  const float out = pid.update(1.0f, 0.0f, 0.01f);
  CHECK(pid.lastInputValid());
  CHECK(isFiniteF(out));
  CHECK(out == doctest::Approx(1.0f + i0 + 0.01f));
  // dt = 0 (two calls at the same stamp) repeats the last output
  CHECK(pid.update(5.0f, 0.0f, 0.0f) == doctest::Approx(out));
}

TEST_CASE("the returned output is output(), to the bit, through growth, saturation and caps") {
  // step() reuses the sum it tested the integrator with as the output: it must be the same sum.
  Pid pid({3.0f, 40.0f, 0.2f}, 25.0f);
  pid.setIntegralLimit(8.0f);
  float x = 0.0f;
  uint32_t seed = 7u;
  for (int i = 0; i < 3000; ++i) {
    seed = seed * 1664525u + 1013904223u;
    const float target = (i / 300) % 2 ? 40.0f : -5.0f;
    const bool sat = (seed >> 28) == 0;  // now and then the output stage says saturated
    const float u = pid.updateHeading(target, x, 0.01f + float(seed >> 26) * 1e-4f, sat);
    CHECK(u == pid.output());
    x += u * 0.01f;
  }
}
