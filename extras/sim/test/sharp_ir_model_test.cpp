// The Sharp GP2Y0A21YK0F model: curve, fold-back, tail, timing, noise, ADC, incidence.
#include <doctest/doctest.h>

#include <cmath>

#include "geometry.h"
#include "models/sharp_ir_model.h"
#include "robot_config.h"
#include "world.h"

using namespace sim;

namespace {

SharpIrParams quiet() {
  SharpIrParams p;  // thesis curve K = 21.6 V cm, C = 0.16 V
  p.noiseV = 0;
  p.adcNoiseCounts = 0;
  p.periodJitterMs = 0;
  return p;
}

}  // namespace

TEST_CASE("inverse curve in range, capped at the peak, folding back below it, flat past 80 cm") {
  SharpIrModel m(quiet(), 1);
  CHECK(m.curveVolts(10) == doctest::Approx(2.32));
  CHECK(m.curveVolts(40) == doctest::Approx(0.70));
  CHECK(m.curveVolts(7) == doctest::Approx(3.1));   // 21.6/7 + 0.16 = 3.25, capped
  CHECK(m.curveVolts(2.75) < m.curveVolts(5.5));    // fold-back: nearer reads lower
  CHECK(m.curveVolts(0) == doctest::Approx(1.5));   // contact
  const double v80 = 21.6 / 80 + 0.16;
  CHECK(m.curveVolts(120) == doctest::Approx(v80));
  CHECK(m.curveVolts(-1) == doctest::Approx(v80));  // nothing in range
}

TEST_CASE("a new reading every ~38 ms, held in between; 0 V before the first") {
  SharpIrModel m(quiet(), 1);
  CHECK(m.outputVolts() == 0.0);
  uint64_t firstUs = 0;
  for (uint64_t t = 0; t < 100000; t += 1000)
    if (m.due(t)) {
      if (!firstUs) firstUs = t;
      m.measure(t, 20, 0, true);
    }
  CHECK(firstUs == 44000);              // 38.3 ms + up to 5 ms warm-up
  CHECK(m.measurements() == 2);         // at 44 and 82 ms
  CHECK(m.outputVolts() == doctest::Approx(21.6 / 20 + 0.16));
}

TEST_CASE("10-bit ADC of the held output, 5 V reference") {
  SharpIrModel m(quiet(), 1);
  m.measure(0, 20, 0, true);  // 1.24 V
  CHECK(m.adcRead() == uint16_t(std::floor(1.24 * 1024 / 5)));
}

TEST_CASE("noise: the readings scatter with the configured standard deviation") {
  SharpIrParams p = quiet();
  p.noiseV = 0.03;
  SharpIrModel m(p, 42);
  double s = 0, ss = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    m.measure(uint64_t(i) * 40000, 30, 0, true);
    s += m.outputVolts();
    ss += m.outputVolts() * m.outputVolts();
  }
  const double mean = s / n, sd = std::sqrt(ss / n - mean * mean);
  CHECK(mean == doctest::Approx(21.6 / 30 + 0.16).epsilon(0.005));
  CHECK(sd == doctest::Approx(0.03).epsilon(0.08));
}

TEST_CASE("incidence: slanted walls read a little further; past the limit the spot is lost") {
  SharpIrModel m(quiet(), 1);
  const double head = m.beamVolts(30, 0, true);
  CHECK(m.beamVolts(30, degToRad(45), true) < head);
  CHECK(m.beamVolts(30, degToRad(45), true) == doctest::Approx(m.curveVolts(30 * 1.03)));
  CHECK(m.beamVolts(30, degToRad(80), true) == doctest::Approx(m.curveVolts(-1)));
  CHECK(m.beamVolts(30, 0, false) == doctest::Approx(m.curveVolts(-1)));
}

TEST_CASE("measured table mode interpolates distance -> volts") {
  SharpIrParams p = quiet();
  p.useTable = true;
  p.tableCm = {1, 6, 10, 40, 80};
  p.tableV = {1.8, 3.1, 2.3, 0.7, 0.4};
  SharpIrModel m(p, 1);
  CHECK(m.curveVolts(25) == doctest::Approx(1.5));
  CHECK(m.curveVolts(3.5) == doctest::Approx(2.45));
  CHECK(m.curveVolts(200) == doctest::Approx(0.4));
}

TEST_CASE("in the world, the sensor sees the wall in front of its mount") {
  RobotConfig c;
  c.gyroEnabled = false;
  c.ir = quiet();
  c.ir.mountXCm = 5;
  World w(c, 3);
  w.addWall({30, -50}, {30, 50});
  CHECK(w.irBeam().distanceCm == doctest::Approx(25));
  w.advanceBy(100000);
  CHECK(w.irVolts() == doctest::Approx(21.6 / 25 + 0.16));
  w.setPose(Pose{0, 0, kPi});  // turned away: nothing within range
  w.advanceBy(100000);
  CHECK(w.irVolts() == doctest::Approx(21.6 / 80 + 0.16));
}
