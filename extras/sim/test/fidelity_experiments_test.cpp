// Loaders and measurement methods of the fidelity check, and the ground-truth recorder.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "fidelity/experiments.h"
#include "recorder.h"
#include "robot_config.h"

using namespace sim;

namespace {
std::string data(const char* f) { return std::string(EL_DATA_DIR) + "/gnbot/" + f; }
RobotConfig robot(const char* n) { return loadRobotFile(std::string(EL_SIM_DIR) + "/robots/" + n + ".robot"); }
}  // namespace

TEST_CASE("sweep files of both layouts load per motor, sorted, with the data's sign") {
  const Sweep l = loadSweep(data("motor_sweep_same_wheels.csv"), Side::Left);
  const Sweep r = loadSweep(data("motor_sweep_same_wheels.csv"), Side::Right);
  CHECK(l.size() == 334);
  CHECK(r.size() == 334);
  CHECK(l.front().pulseUs == 1000);
  CHECK(l.front().rateRadS > 1.5);  // short pulses: clockwise positive for both motors
  CHECK(r.front().rateRadS > 1.5);
  CHECK(loadSweep(data("motor_sweep_fifth.csv"), Side::Right).size() == 100);
  CHECK(loadSweep(data("motor_sweep_l_first.csv"), Side::Left).size() == 100);
  CHECK(loadSweep(data("motor_sweep_l_first.csv"), Side::Right).empty());
  CHECK(loadSweep(data("no_such_file.csv"), Side::Left).empty());
}

TEST_CASE("sweep features of the real data: dead band about 1435-1507 us, saturation about 1.8 rad/s") {
  const SweepFeatures f = sweepFeatures(loadSweep(data("motor_sweep_same_wheels.csv"), Side::Left));
  REQUIRE(f.ok);
  CHECK(f.deadLowUs > 1430);
  CHECK(f.deadLowUs < 1450);
  CHECK(f.deadHighUs > 1495);
  CHECK(f.deadHighUs < 1510);
  CHECK(f.rate1300 == doctest::Approx(1.15).epsilon(0.05));
  CHECK(f.rate1650 == doctest::Approx(-1.15).epsilon(0.05));
  CHECK(f.satLow == doctest::Approx(1.8).epsilon(0.05));
}

TEST_CASE("the simulated sweep pivots on the stopped wheel with the same sign convention") {
  const Sweep s = simulateSweep(robot("gnbot"), Side::Right, {1000, 1300, 1470, 1470, 1650, 2000}, 0.5, 1);
  REQUIRE(s.size() == 6);
  CHECK(s[1].rateRadS > 0.9);
  CHECK(s[2].rateRadS < 0.15);  // slowing down (frame + lag) during this step...
  CHECK(s[3].rateRadS == doctest::Approx(0.0));  // ...stopped in the dead band
  CHECK(s[4].rateRadS < -0.9);
}

TEST_CASE("thesis motor calibration on gnbot finds the dead band and ~1.15 rad/s tops") {
  const ThesisMaps m = thesisMotorCalibration(robot("gnbot"), 3);
  REQUIRE_MESSAGE(m.ok, m.why);
  for (int s = 0; s < 2; ++s) {
    CHECK(m.cw[s].maxUs == 1300);  // short pulses turn the robot clockwise for both motors
    CHECK(m.ccw[s].maxUs == 1650);
    CHECK(m.cw[s].zeroUs > 1430);
    CHECK(m.cw[s].zeroUs < 1455);
    CHECK(m.ccw[s].zeroUs > 1485);
    CHECK(m.ccw[s].zeroUs < 1515);
  }
  CHECK(m.maxWRadS == doctest::Approx(1.13).epsilon(0.06));
  CHECK(m.pulseFor(Side::Left, 0.0) == 0);
  CHECK(m.pulseFor(Side::Left, 0.5) < 1430);
  CHECK(m.pulseFor(Side::Left, -0.5) > 1500);
}

TEST_CASE("driving straight with the thesis rule: forward is forward, speed about d x command") {
  const RobotConfig g = robot("gnbot");
  const ThesisMaps m = thesisMotorCalibration(g, 3);
  REQUIRE(m.ok);
  const double f = simulateStraightSpeed(g, m, 0.5, true, 5);
  const double b = simulateStraightSpeed(g, m, 0.5, false, 6);
  CHECK(f == doctest::Approx(0.5 * g.separationCm).epsilon(0.15));
  CHECK(b == doctest::Approx(-0.5 * g.separationCm).epsilon(0.15));
}

TEST_CASE("IR windows and logs in volts") {
  const std::vector<IrLogRow> log = loadIrLog(data("ir_robot2.csv"));
  REQUIRE(log.size() == 17);
  CHECK(log[0].distanceCm == 1);
  CHECK(log[0].minV == doctest::Approx(363 * 5.0 / 1024));
  const IrWindow w = simulateIrWindow(robot("ir_robot2"), 23, 300, 10, 1);
  CHECK(w.minV <= w.meanV);
  CHECK(w.maxV >= w.meanV);
  CHECK(w.meanV == doctest::Approx(20.26 / 23 + 0.187).epsilon(0.05));
  CHECK(w.maxV - w.minV > 0.02);  // noisy, as the real sensor
}

TEST_CASE("the truth recorder writes a CSV sample every period") {
  World w(robot("gnbot"), 1);
  TruthRecorder rec;
  w.record(&rec, 10000);
  w.servoWrite(Side::Left, 1300);
  w.servoWrite(Side::Right, 1650);
  w.advanceBy(1000000);
  CHECK(rec.samples().size() == 101);  // t = 0, 10 ms, ... 1 s
  CHECK(rec.samples()[1].tS == doctest::Approx(0.01));
  const std::string csv = rec.csv();
  CHECK(csv.compare(0, 47, "t_s,x_cm,y_cm,heading_deg,left_cm_s,right_cm_s\n") == 0);
  CHECK(rec.samples().back().xCm > 5);  // 1.15 rad/s x 9 cm ~ 10 cm/s after the ramp
  CHECK(std::fabs(rec.samples().back().leftCmS - rec.samples().back().rightCmS) < 1.5);
  REQUIRE(makeDirs(EL_OUT_DIR));
  REQUIRE(rec.writeCsv(std::string(EL_OUT_DIR) + "/truth.csv"));
}
