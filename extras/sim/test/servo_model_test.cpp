// The servo model: dead band, slope, saturation, per-direction asymmetry, lag, frames, tables.
#include <doctest/doctest.h>

#include <cmath>

#include "models/servo_model.h"

using namespace sim;

namespace {

ServoParams parametric() {
  ServoParams p;
  p.useTable = false;
  p.deadLowUs = 1440;
  p.deadHighUs = 1500;
  p.slopeLow = 0.01;
  p.slopeHigh = 0.008;
  p.satLow = 1.8;
  p.satHigh = 1.6;
  p.shape = ServoShape::Linear;
  p.units = RateUnits::WheelRadS;
  p.lagMs = 0;
  return p;
}

}  // namespace

TEST_CASE("dead band: no motion inside, motion just outside, per-direction slope and saturation") {
  ServoModel m(parametric(), 3.0, 9.0);
  CHECK(m.curveRate(1440) == 0.0);
  CHECK(m.curveRate(1470) == 0.0);
  CHECK(m.curveRate(1500) == 0.0);
  CHECK(m.curveRate(1430) == doctest::Approx(0.10));    // short pulses: positive, slope 0.01
  CHECK(m.curveRate(1510) == doctest::Approx(-0.08));   // long pulses: negative, slope 0.008
  CHECK(m.curveRate(1000) == doctest::Approx(1.8));     // saturated
  CHECK(m.curveRate(2000) == doctest::Approx(-1.6));
}

TEST_CASE("tanh shape starts with the edge slope and approaches saturation") {
  ServoParams p = parametric();
  p.shape = ServoShape::Tanh;
  ServoModel m(p, 3.0, 9.0);
  CHECK(m.curveRate(1439) == doctest::Approx(0.01).epsilon(1e-3));
  CHECK(m.curveRate(1000) < 1.8);
  CHECK(m.curveRate(1000) > 0.97 * 1.8);
}

TEST_CASE("gain, offset and mount") {
  ServoParams p = parametric();
  p.gain = 1.2;
  p.offsetUs = 10;
  p.mount = -1;
  ServoModel m(p, 3.0, 9.0);
  CHECK(m.curveRate(1440) == doctest::Approx(0.10 * 1.2));  // acts like 1430
  CHECK(m.curveRate(1455) == 0.0);
  CHECK(m.steadyWheelRadS(1440) == doctest::Approx(-0.12));  // mirrored: short pulses go backward
}

TEST_CASE("unit conversion: pivot rate x separation / radius is the wheel speed") {
  ServoParams p = parametric();
  p.units = RateUnits::PivotRadS;
  ServoModel m(p, 3.0, 9.0);
  CHECK(m.steadyWheelRadS(1430) == doctest::Approx(0.10 * 9.0 / 3.0));
  p.unitsWheelRadiusCm = 2.0;  // measured with smaller wheels: same shaft speed whatever this robot's wheels
  ServoModel m2(p, 3.0, 9.0);
  CHECK(m2.steadyWheelRadS(1430) == doctest::Approx(0.10 * 9.0 / 2.0));
  p.units = RateUnits::RimCmS;
  ServoModel m3(p, 3.0, 9.0);
  CHECK(m3.steadyWheelRadS(1430) == doctest::Approx(0.10 / 2.0));
}

TEST_CASE("first-order lag: 63 % of a step after one time constant") {
  ServoParams p = parametric();
  p.lagMs = 25;
  ServoModel m(p, 3.0, 9.0);
  m.command(1000);  // target 1.8 rad/s
  uint64_t t = 0;
  for (int i = 0; i < 25; ++i, t += 1000) m.advance(t, 0.001);
  CHECK(m.wheelRadS() == doctest::Approx(1.8 * (1 - std::exp(-1.0))).epsilon(1e-6));
  for (int i = 0; i < 500; ++i, t += 1000) m.advance(t, 0.001);
  CHECK(m.wheelRadS() == doctest::Approx(1.8).epsilon(1e-6));
  m.stop();  // no pulses: decays to 0 from the next frame (at most 20 ms later)
  for (int i = 0; i < 20 + 250; ++i, t += 1000) m.advance(t, 0.001);
  CHECK(std::fabs(m.wheelRadS()) < 1.8 * std::exp(-10.0) * 1.01);
}

TEST_CASE("50 Hz frames: a width written mid-frame acts from the next frame") {
  ServoModel m(parametric(), 3.0, 9.0);
  m.command(1430);
  m.advance(0, 0.001);  // frame at t = 0
  CHECK(m.latchedUs() == 1430);
  m.command(1000);
  m.advance(5000, 0.001);
  m.advance(19000, 0.001);
  CHECK(m.latchedUs() == 1430);
  m.advance(20000, 0.001);
  CHECK(m.latchedUs() == 1000);
}

TEST_CASE("a pulse acts from its end, within the step that holds it, not at a later frame") {
  ServoParams p = parametric();
  p.lagMs = 25;
  ServoModel m(p, 3.0, 9.0);  // its own frames at 0, 20, 40 ms: a pulse does not wait for them
  m.pulse(1000, 5300);  // target 1.8 rad/s from 5.3 ms
  uint64_t t = 0;
  for (; t < 5000; t += 1000) m.advance(t, 0.001);
  CHECK(m.wheelRadS() == 0.0);
  CHECK(m.latchedUs() == 0);
  m.advance(t, 0.001);  // the step [5, 6) ms: driven for its last 0.7 ms
  t += 1000;
  CHECK(m.latchedUs() == 1000);
  CHECK(m.wheelRadS() == doctest::Approx(1.8 * (1 - std::exp(-0.7 / 25.0))).epsilon(1e-9));
  for (; t < 30000; t += 1000) m.advance(t, 0.001);  // 24.7 ms after the pulse's end, a frame between
  CHECK(m.wheelRadS() == doctest::Approx(1.8 * (1 - std::exp(-24.7 / 25.0))).epsilon(1e-9));
  CHECK(m.pulsed());
  // The next pulse, of another width, takes over at its end; an equal one changes nothing.
  m.pulse(1000, 45300);
  for (; t < 45000; t += 1000) m.advance(t, 0.001);
  const double before = m.wheelRadS();
  m.pulse(1470, 65250);  // inside the dead band
  for (; t < 65000; t += 1000) m.advance(t, 0.001);
  CHECK(m.latchedUs() == 1000);
  CHECK(m.wheelRadS() > before);
  const double at65 = m.wheelRadS();
  m.advance(t, 0.001);
  t += 1000;
  CHECK(m.latchedUs() == 1470);
  // 0.25 ms more toward 1.8, then 0.75 ms toward 0
  const double mid = at65 + (1.8 - at65) * (1 - std::exp(-0.25 / 25.0));
  CHECK(m.wheelRadS() == doctest::Approx(mid * std::exp(-0.75 / 25.0)).epsilon(1e-9));
  // stop() after pulses: at once (from the step not yet taken), not at the next frame.
  m.pulse(1000, t + 100);
  m.advance(t, 0.001);
  t += 1000;
  CHECK(m.latchedUs() == 1000);
  m.stop();
  m.advance(t, 0.001);
  CHECK(m.latchedUs() == 0);
  CHECK_FALSE(m.pulsed());
}

TEST_CASE("a command after pulses goes back to the model's own frames") {
  ServoModel m(parametric(), 3.0, 9.0);
  m.pulse(1000, 300);
  m.advance(0, 0.001);
  CHECK(m.latchedUs() == 1000);
  m.command(1430);
  CHECK_FALSE(m.pulsed());
  m.advance(1000, 0.001);
  m.advance(19000, 0.001);
  CHECK(m.latchedUs() == 1000);
  m.advance(20000, 0.001);
  CHECK(m.latchedUs() == 1430);
}

TEST_CASE("measured table: linear interpolation, clamped ends, quantisation floor zeroed") {
  ServoParams p;
  p.useTable = true;
  p.tablePulseUs = {1000, 1200, 1400, 1450, 1500, 1550, 2000};
  p.tableRate = {1.8, 1.6, 0.4, 0.004, -0.003, -0.5, -1.7};
  p.units = RateUnits::WheelRadS;
  p.lagMs = 0;
  ServoModel m(p, 3.0, 9.0);
  CHECK(m.curveRate(1100) == doctest::Approx(1.7));
  CHECK(m.curveRate(1300) == doctest::Approx(1.0));
  CHECK(m.curveRate(1450) == 0.0);  // 0.004 < 0.01 reads as 0
  CHECK(m.curveRate(1475) == 0.0);
  CHECK(m.curveRate(1525) == doctest::Approx(-0.25));
  CHECK(m.curveRate(900) == doctest::Approx(1.8));
  CHECK(m.curveRate(2100) == doctest::Approx(-1.7));
}

TEST_CASE("table smoothing removes noise but keeps the dead band and its edges") {
  ServoParams p;
  p.useTable = true;
  for (int u = 1000; u <= 2000; u += 3) {
    p.tablePulseUs.push_back(u);
    double r = u < 1440 ? 0.01 * (1440 - u) : (u > 1500 ? -0.01 * (u - 1500) : 0.0);
    r += ((u / 3) % 2 ? 0.03 : -0.03) * (r != 0);  // alternating "measurement noise"
    p.tableRate.push_back(r);
  }
  p.tableSmoothUs = 12;
  p.units = RateUnits::WheelRadS;
  ServoModel m(p, 3.0, 9.0);
  CHECK(m.curveRate(1300) == doctest::Approx(1.40).epsilon(0.01));
  CHECK(m.curveRate(1441) == 0.0);
  CHECK(m.curveRate(1498) == 0.0);
  CHECK(m.curveRate(1420) > 0.1);
  CHECK(m.curveRate(1520) < -0.1);
}
