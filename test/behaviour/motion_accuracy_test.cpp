// The motion planner in the virtual GNBot (extras/sim World, robot file robots/gnbot.robot) with a
// known, ideal calibration, measured against the world's ground truth: a 30 cm square, a 30 cm
// circle, a 1 m straight line and a 5 cm segment, each with three seeds, plus a stall and a
// timeout. The whole library path is used: Robot (robot.h) = the Mpu6050 driver on the world's I2C
// bus, the Mixer over two servo adapters writing into the world, SharpIr on its ADC, and the
// MotionPlanner, configured through Robot::apply(CalibrationRecord).
//
// The ideal calibration (what a perfect self-calibration would store):
//  - gyro: bias and sensitivity error read from the world's MPU6050 model;
//  - servo maps: per motor and direction, the thesis's line through the dead-band edge and the top
//    of the linear region of the TRUE servo curve (ServoModel::steadyWheelRadS, noise-free, 1 us
//    steps): the edge is the first pulse outside the dead band, the top the first pulse whose rate
//    reaches SweepFitConfig::linearFraction of the saturation rate (the library's own definition);
//  - speed model: the steady robot speed the world gives (wheel radius, surface factors) for four
//    forward and four backward commands sent through those maps (what step E would measure);
//  - heading PID: the library's relay auto-tuner run in the world, Tyreus-Luyben PID rule.
// Paths are written as CSV (TruthRecorder) and SVG (sim::SvgPlot) into EL_OUT_DIR.
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <random>
#include <string>
#include <vector>

#include "encoderless/calib/calibration_record.h"
#include "encoderless/calib/calibration_store.h"
#include "encoderless/control/relay_autotuner.h"
#include "encoderless/motor/sweep_fit.h"
#include "encoderless/robot.h"
#include "fakes/fake_eeprom.h"
#include "recorder.h"
#include "svg_plot.h"
#include "world.h"

using namespace encoderless;

namespace {

const uint32_t kTickUs = 5000;  // the loop: 200 Hz, the gyro's sample rate
// A sketch's loop() runs much faster than the gyro (the native runtime's GNBot: ~0.5 ms per loop).
const uint32_t kFastTickUs = 500;
const uint32_t kSeeds[] = {1, 2, 3};

// The ServoOutput seam onto one servo of the world. powered = false: the servo gets no pulses
// whatever the library asks (a cut supply wire: the wheel stands still).
struct SimServo {
  sim::World* world;
  sim::Side side;
  bool powered = true;
  void writeMicroseconds(uint16_t us) {
    if (powered) world->servoWrite(side, us);
    else world->servoStop(side);
  }
  void stop() { world->servoStop(side); }
};

// The AnalogInput seam on the world's IR channel.
struct SimAdc {
  sim::World* world;
  uint16_t readRaw() { return world->irAdc(); }
  uint16_t maxRaw() const { return 1023; }
  float referenceVolts() const { return 5.0f; }
};

typedef Robot<fakes::FakeI2cBus, SimServo, SimServo, SimAdc> SimRobot;

std::string outDir() {
  sim::makeDirs(EL_OUT_DIR);
  return EL_OUT_DIR;
}

sim::RobotConfig defaultRobot() { return sim::loadRobotFile(std::string(EL_SIM_DIR) + "/robots/gnbot.robot"); }

// ---- the ideal calibration, from the world's own models ----

// Robot yaw rate (rad/s, CCW positive) with only this wheel at a constant pulse, the other still:
// the quantity the servo maps are in (the thesis's pivot sweep), noise-free.
double pivotRateRadS(const sim::World& w, sim::Side s, double pulseUs) {
  const sim::RobotConfig& c = w.robot();
  const double r = s == sim::Side::Left ? c.leftWheelRadiusCm : c.rightWheelRadiusCm;
  const double g = w.servo(s).steadyWheelRadS(pulseUs) * r * c.surface.speedFactor;
  return (s == sim::Side::Left ? -g : g) / c.separationCm;
}

// Robot linear speed (cm/s, signed) the world settles to for a pair of constant pulses.
double steadySpeedCmS(const sim::World& w, uint16_t leftUs, uint16_t rightUs) {
  const sim::RobotConfig& c = w.robot();
  const double gl = w.servo(sim::Side::Left).steadyWheelRadS(leftUs) * c.leftWheelRadiusCm;
  const double gr = w.servo(sim::Side::Right).steadyWheelRadS(rightUs) * c.rightWheelRadiusCm;
  const double v = 0.5 * (gl + gr) * c.surface.speedFactor;
  return v * (v >= 0 ? c.surface.forwardFactor : c.surface.backwardFactor);
}

// The two sides of one servo: thesis lines through the true curve's dead-band edge and the top of
// its linear region (first pulse reaching linearFraction of the rate at the sweep's end).
void idealServoSides(const sim::World& w, sim::Side s, ServoSideCalib out[2]) {
  const int lo = 1000, hi = 2000;
  // The dead band: the longest run of pulses with zero rate.
  int bestA = 0, bestB = -1;
  for (int p = lo; p <= hi; ++p) {
    if (pivotRateRadS(w, s, p) != 0.0) continue;
    int q = p;
    while (q + 1 <= hi && pivotRateRadS(w, s, q + 1) == 0.0) ++q;
    if (q - p > bestB - bestA) bestA = p, bestB = q;
    p = q;
  }
  REQUIRE(bestB > bestA);
  const uint16_t stop = uint16_t((bestA + bestB) / 2);
  const float fraction = SweepFitConfig().linearFraction;
  for (int side = 0; side < 2; ++side) {  // 0: short pulses, 1: long pulses
    const int dir = side == 0 ? -1 : 1;
    const int edge = side == 0 ? bestA - 1 : bestB + 1;
    const double sat = pivotRateRadS(w, s, side == 0 ? lo : hi);
    int top = edge;
    while (top + dir >= lo && top + dir <= hi && fabs(pivotRateRadS(w, s, top)) < fraction * fabs(sat)) top += dir;
    ServoSideCalib c;
    c.deadZoneRateRadS = float(pivotRateRadS(w, s, edge));
    c.topRateRadS = float(pivotRateRadS(w, s, top));
    c.stopPulseUs = stop;
    c.deadZonePulseUs = uint16_t(edge);
    c.topPulseUs = uint16_t(top);
    c.yawSign = int8_t(c.topRateRadS > 0 ? 1 : -1);
    c.reserved = 0;
    // Which side rolls this wheel forward: the left wheel forward turns the robot clockwise.
    const bool forward = (s == sim::Side::Left) == (c.topRateRadS < 0);
    out[forward ? kForward : kBackward] = c;
  }
}

// commandsRadS (n of them, ascending): measure the speed model at these commands instead.
CalibrationRecord idealCalibration(sim::World& w, const float* commandsRadS = nullptr, uint8_t n = 0) {
  CalibrationRecord r = CalibrationRecord::defaults();
  REQUIRE(w.imu() != nullptr);
  r.gyroBiasDps = float(w.imu()->trueBiasDps(2));
  r.gyroScale = float(1.0 / (1.0 + w.imu()->params().sensitivityError));
  ServoSideCalib sides[2];
  idealServoSides(w, sim::Side::Left, sides);
  r.servo[kLeftMotor][kForward] = sides[kForward];
  r.servo[kLeftMotor][kBackward] = sides[kBackward];
  idealServoSides(w, sim::Side::Right, sides);
  r.servo[kRightMotor][kForward] = sides[kForward];
  r.servo[kRightMotor][kBackward] = sides[kBackward];
  // Speed model: what step E would measure, at four commands per direction. The maps are straight
  // lines through a bumpy measured curve, so the true speed bends between any two points (by up to
  // 10 % here); the points are therefore put where the planner drives: the commands that give half,
  // one and one and a half times the cruise speed, and the top of the maps.
  const ServoMap lm = servoMapFromCalibration(r.servo[kLeftMotor][kForward], r.servo[kLeftMotor][kBackward]);
  const ServoMap rm = servoMapFromCalibration(r.servo[kRightMotor][kForward], r.servo[kRightMotor][kBackward]);
  REQUIRE(lm.valid());
  REQUIRE(rm.valid());
  const float cruise = PlannerConfig().cruiseSpeedCmS;
  for (uint8_t d = 0; d < 2; ++d) {
    const bool back = d == kBackward;
    auto speedAt = [&](float c) {
      const MixResult m = mixRates(lm, rm, back ? -c : c, 0.0f);
      return fabs(steadySpeedCmS(w, lm.toPulse(m.leftRadS).pulseUs, rm.toPulse(m.rightRadS).pulseUs));
    };
    const float top = maxForwardRadS(lm, rm, back);
    REQUIRE(top > 0.2f);
    const float want[kSpeedPointsMax] = {0.25f * cruise, 0.5f * cruise, 0.75f * cruise, cruise, 1.5f * cruise, 0.0f};
    const uint8_t points = commandsRadS ? n : kSpeedPointsMax;
    for (uint8_t i = 0; i < points; ++i) {
      float c = commandsRadS ? fminf(commandsRadS[i], top) : top;
      if (!commandsRadS && want[i] > 0.0f) {  // bisection on the (nearly monotonic) true curve
        float a = 0.0f, b = top;
        for (int k = 0; k < 40; ++k) (speedAt(0.5f * (a + b)) < want[i] ? a : b) = 0.5f * (a + b);
        c = 0.5f * (a + b);
      }
      REQUIRE((i == 0 || c > r.speed[d][i - 1].commandRadS));
      r.speed[d][i].commandRadS = c;
      r.speed[d][i].speedCmS = float(speedAt(c));
    }
    r.speedPointCount[d] = points;
  }
  r.irKVoltCm = float(w.robot().ir.kVcm);
  r.irCVolt = float(w.robot().ir.cV);
  r.stepsDone = kStepsAll;
  return r;
}

// ---- one robot in one world ----

struct Rig {
  sim::World world;
  SimServo left, right;
  SimAdc adc;
  SimRobot robot;
  sim::TruthRecorder truth;
  CalibrationRecord calib;
  double path0 = 0;
  uint32_t tickUs = kTickUs;
  float yaw0 = 0;  // the gyro's yaw when the true pose was set to 0
  const float* speedCommands = nullptr;  // see idealCalibration()
  uint8_t speedCommandCount = 0;

  explicit Rig(const sim::RobotConfig& cfg, uint32_t seed)
      : world(cfg, seed),
        left{&world, sim::Side::Left},
        right{&world, sim::Side::Right},
        adc{&world},
        robot(world.i2c(), left, right, adc) {}

  uint32_t now() const { return uint32_t(world.nowUs()); }
  Status tick() {
    world.advanceBy(tickUs);
    return robot.update(now());
  }
  void idle(double s) {
    for (int i = 0; i < int(s * 1e6 / kTickUs + 0.5); ++i) {
      robot.imu.setStationary(true);
      robot.imu.update(now());
      world.advanceBy(kTickUs);
    }
  }

  // Start the gyro, install the ideal calibration, tune the heading PID with the relay tuner.
  void start(const CalibrationRecord* given = nullptr) {
    REQUIRE(robot.begin(now()) == Status::Ok);
    calib = given ? *given : idealCalibration(world, speedCommands, speedCommandCount);
    REQUIRE(robot.apply(calib) == Status::Ok);
    idle(0.3);
    if (!given) {
      RelayAutotunerConfig rc;
      rc.relayRateDps = robot.motors.maxYawRateDps();
      RelayAutotuner tuner(rc);
      REQUIRE(tuner.begin(now(), robot.yawDeg()) == Status::Busy);
      for (int i = 0; i < 4000 && !tuner.isDone(); ++i) {
        robot.motors.drive(0.0f, tuner.update(now(), robot.yawDeg()));
        world.advanceBy(kTickUs);
        robot.imu.update(now());
      }
      robot.motors.stop();
      const TuningResult t = tuner.result(TuningRule::TyreusLuybenPid);
      REQUIRE(t.status == Status::Ok);
      calib.pidKu = t.ultimateGain;
      calib.pidTuS = t.ultimatePeriodS;
      calib.pidKp = t.gains.kp;
      calib.pidKi = t.gains.ki;
      calib.pidKd = t.gains.kd;
      calib.stepsDone |= kStepRelayTuner;
      REQUIRE(robot.apply(calib) == Status::Ok);
      idle(1.0);
    }
    robot.motion.begin(now(), robot.yawDeg());
    yaw0 = robot.yawDeg();
    // Measure from here: the pose after tuning is the origin of the run.
    sim::Pose p;
    world.setPose(p);
    world.record(&truth, 10000);
    path0 = world.pathLengthCm();
  }

  // Run the queued motion to its end (bounded), then let the wheels spin down.
  Status run(double maxS) {
    Status s = Status::Busy;
    for (int i = 0; i < int(maxS * 1e6 / tickUs) && s == Status::Busy; ++i) s = tick();
    for (int i = 0; i < int(0.5e6 / tickUs); ++i) tick();
    return s;
  }
  double path() const { return world.pathLengthCm() - path0; }
  double headingDeg() const { return world.pose().headingRad * 180.0 / M_PI; }
};

std::vector<double> xs(const sim::TruthRecorder& r) {
  std::vector<double> v;
  for (const sim::TruthSample& s : r.samples()) v.push_back(s.xCm);
  return v;
}
std::vector<double> ys(const sim::TruthRecorder& r) {
  std::vector<double> v;
  for (const sim::TruthSample& s : r.samples()) v.push_back(s.yCm);
  return v;
}

// Least-squares circle (Kasa fit) through the points: centre and radius.
void fitCircle(const std::vector<double>& x, const std::vector<double>& y, double& cx, double& cy, double& r) {
  // Solve for a, b, c in x^2 + y^2 + a x + b y + c = 0 (normal equations, 3x3, Cramer).
  double sxx = 0, sxy = 0, syy = 0, sx = 0, sy = 0, n = 0, sxz = 0, syz = 0, sz = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double z = x[i] * x[i] + y[i] * y[i];
    sxx += x[i] * x[i], sxy += x[i] * y[i], syy += y[i] * y[i], sx += x[i], sy += y[i], n += 1;
    sxz += x[i] * z, syz += y[i] * z, sz += z;
  }
  const double m[3][3] = {{sxx, sxy, sx}, {sxy, syy, sy}, {sx, sy, n}};
  const double v[3] = {-sxz, -syz, -sz};
  auto det = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double d = det(m);
  double sol[3];
  for (int k = 0; k < 3; ++k) {
    double mk[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) mk[i][j] = j == k ? v[i] : m[i][j];
    sol[k] = det(mk) / d;
  }
  cx = -sol[0] / 2;
  cy = -sol[1] / 2;
  r = sqrt(cx * cx + cy * cy - sol[2]);
}

void writePlot(const std::string& name, const std::string& title, const std::vector<Rig*>& rigs,
               const std::vector<double>& idealX, const std::vector<double>& idealY) {
  sim::SvgPlot plot(title, "x (cm)", "y (cm)");
  sim::PlotStyle dashed;
  dashed.dashed = true;
  dashed.color = "#888888";
  if (!idealX.empty()) plot.addPath("commanded", idealX, idealY, dashed);
  for (size_t i = 0; i < rigs.size(); ++i) {
    plot.addPath("seed " + std::to_string(kSeeds[i]), xs(rigs[i]->truth), ys(rigs[i]->truth));
    CHECK(rigs[i]->truth.writeCsv(outDir() + "/" + name + "_seed" + std::to_string(kSeeds[i]) + ".csv"));
  }
  CHECK(plot.write(outDir() + "/" + name + ".svg"));
}

void printCalibration(const CalibrationRecord& c) {
  for (uint8_t m = 0; m < 2; ++m)
    for (uint8_t d = 0; d < 2; ++d) {
      const ServoSideCalib& s = c.servo[m][d];
      printf("  %s %s: stop %u, edge %u us (%+.3f rad/s), top %u us (%+.3f rad/s)\n", m ? "right" : "left ",
             d ? "backward" : "forward ", s.stopPulseUs, s.deadZonePulseUs, s.deadZoneRateRadS, s.topPulseUs,
             s.topRateRadS);
    }
  for (uint8_t d = 0; d < 2; ++d) {
    printf("  speed %s:", d ? "backward" : "forward ");
    for (uint8_t i = 0; i < c.speedPointCount[d]; ++i)
      printf(" %.3f rad/s -> %.2f cm/s;", c.speed[d][i].commandRadS, c.speed[d][i].speedCmS);
    printf("\n");
  }
  printf("  gyro bias %+.3f deg/s, scale %.4f; PID Ku %.2f Tu %.3f s -> Kp %.2f Ki %.2f Kd %.3f\n", c.gyroBiasDps,
         c.gyroScale, c.pidKu, c.pidTuS, c.pidKp, c.pidKi, c.pidKd);
}

}  // namespace

TEST_CASE("ideal calibration of the virtual GNBot is plausible") {
  sim::World w(defaultRobot(), 1);
  const CalibrationRecord c = idealCalibration(w);
  printf("ideal calibration (robot file %s):\n", w.robot().name.c_str());
  printCalibration(c);
  CHECK(c.isPlausible());
}

TEST_CASE("ideal calibration as an EEPROM image for the example sketches") {
  // For the native runtime: extras/sim/arduino/run_sketch examples/DriveSquare --eeprom <copy of it>
  Rig r(defaultRobot(), 1);
  r.start();
  fakes::FakeEeprom eeprom(4096);  // the virtual robot board's EEPROM size
  CalibrationStore<fakes::FakeEeprom> store(eeprom);
  REQUIRE(store.save(r.calib) == Status::Ok);
  CalibrationRecord back;
  REQUIRE(store.load(back) == Status::Ok);
  CHECK(memcmp(&back, &r.calib, sizeof back) == 0);
  const std::string path = outDir() + "/motion_gnbot_ideal.eeprom";
  FILE* f = fopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  CHECK(fwrite(eeprom.data(), 1, eeprom.size(), f) == eeprom.size());
  fclose(f);
  printf("ideal calibration EEPROM image: %s\n", path.c_str());
}

TEST_CASE("30 cm square closes within 1.5 cm") {
  std::vector<Rig*> rigs;
  for (uint32_t seed : kSeeds) {
    Rig* r = new Rig(defaultRobot(), seed);
    rigs.push_back(r);
    r->start();
    if (seed == kSeeds[0]) printCalibration(r->calib);
    REQUIRE(r->robot.motion.square(30.0f, 5.0f) == Status::Ok);
    const double t0 = r->world.nowUs() * 1e-6;
    CHECK(r->run(120) == Status::Ok);
    const sim::Pose& p = r->world.pose();
    // the far corner (after two sides) should be at (30, 30)
    double farErr = 1e9;
    for (const sim::TruthSample& s : r->truth.samples()) farErr = fmin(farErr, hypot(s.xCm - 30, s.yCm - 30));
    const double closure = hypot(p.xCm, p.yCm);
    printf("square 30 cm, seed %u: closure %.2f cm (end %+.2f, %+.2f), heading %+.2f deg off 360, nearest to "
           "far corner %.2f cm, %.1f s\n",
           seed, closure, p.xCm, p.yCm, r->headingDeg() - 360.0, farErr, r->world.nowUs() * 1e-6 - t0);
    CAPTURE(seed);
    CHECK(closure < 1.5);
  }
  writePlot("motion_square", "30 cm square, ideal calibration (virtual GNBot)", rigs, {0, 30, 30, 0, 0},
            {0, 0, 30, 30, 0});
  for (Rig* r : rigs) delete r;
}

TEST_CASE("30 cm circle's diameter within 2 %") {
  std::vector<Rig*> rigs;
  std::vector<double> ix, iy;
  for (int i = 0; i <= 360; ++i) {
    ix.push_back(15 * sin(i * M_PI / 180));
    iy.push_back(15 - 15 * cos(i * M_PI / 180));
  }
  for (int run = 0; run < 4; ++run) {
    // three seeds, then seed 1 again with a loop ten times faster than the gyro's samples
    const uint32_t seed = kSeeds[run % 3];
    Rig* r = new Rig(defaultRobot(), seed);
    if (run < 3) rigs.push_back(r);
    r->start();
    if (run == 3) r->tickUs = kFastTickUs;
    REQUIRE(r->robot.motion.circle(30.0f, 5.0f) == Status::Ok);
    CHECK(r->run(120) == Status::Ok);
    double cx, cy, radius;
    fitCircle(xs(r->truth), ys(r->truth), cx, cy, radius);
    const double errPct = (2 * radius - 30.0) / 30.0 * 100.0;
    const sim::Pose& p = r->world.pose();
    printf("circle 30 cm, seed %u, loop %.1f ms: fitted diameter %.2f cm (%+.2f %%), centre (%+.2f, %+.2f), closure %.2f cm, "
           "heading %+.2f deg off 360, path %.1f cm (pi D = %.1f)\n",
           seed, r->tickUs * 1e-3, 2 * radius, errPct, cx, cy, hypot(p.xCm, p.yCm), r->headingDeg() - 360.0, r->path(),
           M_PI * 30);
    CAPTURE(seed);
    CAPTURE(r->tickUs);
    CHECK(fabs(errPct) < 2.0);
    if (run == 3) delete r;
  }
  writePlot("motion_circle", "30 cm circle, ideal calibration (virtual GNBot)", rigs, ix, iy);
  for (Rig* r : rigs) delete r;
}

TEST_CASE("1 m straight ends within 2 cm of its target laterally") {
  std::vector<Rig*> rigs;
  for (uint32_t seed : kSeeds) {
    Rig* r = new Rig(defaultRobot(), seed);
    rigs.push_back(r);
    r->start();
    REQUIRE(r->robot.motion.straight(100.0f, 5.0f) == Status::Ok);
    CHECK(r->run(120) == Status::Ok);
    const sim::Pose& p = r->world.pose();
    printf("straight 100 cm, seed %u: end (%.2f, %+.2f): lateral %+.2f cm, along %+.2f cm, heading %+.2f deg\n", seed,
           p.xCm, p.yCm, p.yCm, p.xCm - 100.0, r->headingDeg());
    CAPTURE(seed);
    CHECK(fabs(p.yCm) < 2.0);
  }
  writePlot("motion_straight_1m", "1 m straight, ideal calibration (virtual GNBot)", rigs, {0, 100}, {0, 0});
  for (Rig* r : rigs) delete r;
}

TEST_CASE("5 cm segment within 0.5 cm of its length") {
  std::vector<Rig*> rigs;
  for (uint32_t seed : kSeeds) {
    for (float cm : {5.0f, -5.0f}) {
      Rig* r = new Rig(defaultRobot(), seed);
      if (cm > 0) rigs.push_back(r);
      r->start();
      REQUIRE(r->robot.motion.straight(cm, 5.0f) == Status::Ok);
      CHECK(r->run(30) == Status::Ok);
      const sim::Pose& p = r->world.pose();
      printf("straight %+.0f cm, seed %u: moved %+.3f cm (error %+.3f cm), path %.3f cm, lateral %+.3f cm\n", cm, seed,
             p.xCm, p.xCm - cm, r->path(), p.yCm);
      CAPTURE(seed);
      CAPTURE(cm);
      CHECK(fabs(p.xCm - cm) < 0.5);
      if (cm < 0) delete r;
    }
  }
  writePlot("motion_straight_5cm", "5 cm segment, ideal calibration (virtual GNBot)", rigs, {0, 5}, {0, 0});
  for (Rig* r : rigs) delete r;
}

TEST_CASE("a turn with the servos unpowered ends as Stalled; one that cannot finish in time as Timeout") {
  const sim::RobotConfig cfg = defaultRobot();
  CalibrationRecord calib;
  {
    Rig tuned(cfg, 1);
    tuned.start();
    calib = tuned.calib;
  }
  SUBCASE("stall: servo supply cut") {
    Rig r(cfg, 2);
    r.start(&calib);
    r.left.powered = r.right.powered = false;
    REQUIRE(r.robot.motion.turn(90.0f) == Status::Ok);
    REQUIRE(r.robot.motion.straight(20.0f) == Status::Ok);
    const uint32_t t0 = r.now();
    Status s = Status::Busy;
    while (s == Status::Busy && elapsedS(r.now(), t0) < 30.0f) s = r.tick();
    const float took = elapsedS(r.now(), t0);
    printf("unpowered turn: %s after %.2f s (stall time %.2f s), heading moved %.2f deg\n", toString(s), took,
           r.robot.motion.config().stallTimeS, r.headingDeg());
    CHECK(s == Status::Stalled);
    CHECK(took < r.robot.motion.config().stallTimeS + 0.5f);
    CHECK(r.robot.motion.isDone());
    CHECK_FALSE(r.world.servo(sim::Side::Left).commanded());
    CHECK_FALSE(r.world.servo(sim::Side::Right).commanded());
  }
  SUBCASE("timeout: servos that give a twentieth of their calibrated rate (flat battery)") {
    sim::RobotConfig weak = cfg;
    weak.left.gain *= 0.05;
    weak.right.gain *= 0.05;
    Rig r(weak, 2);
    r.start(&calib);
    REQUIRE(r.robot.motion.turn(90.0f) == Status::Ok);
    const uint32_t t0 = r.now();
    Status s = Status::Busy;
    while (s == Status::Busy && elapsedS(r.now(), t0) < 60.0f) s = r.tick();
    const float took = elapsedS(r.now(), t0);
    const PlannerConfig& pc = r.robot.motion.config();
    const float expected = 90.0f / (0.5f * r.robot.motors.maxYawRateDps()) + 1.0f;
    const float limit = pc.timeoutFactor * expected + pc.timeoutMarginS;
    printf("weak turn: %s after %.2f s (timeout %.2f s), heading moved %.2f deg of 90\n", toString(s), took, limit,
           r.headingDeg());
    CHECK(s == Status::Timeout);
    CHECK(took == doctest::Approx(limit).epsilon(0.05));
    CHECK(r.headingDeg() > 20.0);  // it did turn, just too slowly: not a stall
    CHECK(r.robot.motion.isDone());
  }
}

TEST_CASE("wall bounce (examples/WallBounce's loop) in a 1.5 m arena") {
  // The example's strategy on the same planner calls: drive until the IR sees a wall within 15 cm
  // or the leg has lasted 1.5 arena widths (a wall met at a grazing angle gives the IR no echo),
  // stop, turn by a random 90..270 deg, drive on. Legs must stay straight (heading held), turns
  // must not fail, and the robot must keep bouncing.
  Rig r(defaultRobot(), 1);
  r.start();
  const float arenaCm = 150.0f, legS = 1.5f * arenaCm / 5.0f;
  r.world.addArena(-75, -75, 75, 75);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> angle(90, 270);
  REQUIRE(r.robot.motion.drive(5.0f, 0.0f, legS) == Status::Ok);
  bool turning = false;
  int bounces = 0, legsTimedOut = 0, failures = 0;
  double worstLegHeadingErr = 0;
  const uint64_t blocked0 = r.world.blockedSteps();
  const double durationS = 300;
  for (int i = 0; i < int(durationS * 1e6 / r.tickUs); ++i) {
    const Status s = r.tick();
    if (s == Status::Stalled || s == Status::Timeout) ++failures;
    if (!turning) {
      const Status ir = r.robot.ir.status();
      const bool wall = (ir == Status::Ok && r.robot.ir.distanceCm() < 15.0f) || ir == Status::TooClose;
      if (r.robot.motion.currentSegment() == SegmentKind::Drive && !r.world.touchingWall() &&
          r.robot.motion.commandedSpeedCmS() > 4.9f)
        worstLegHeadingErr =
            fmax(worstLegHeadingErr, fabs(r.headingDeg() - (r.robot.motion.targetHeadingDeg() - r.yaw0)));
      if (wall || r.robot.motion.isDone()) {
        if (!wall) ++legsTimedOut;
        r.robot.motion.stop();
        REQUIRE(r.robot.motion.turn(float(angle(rng))) == Status::Ok);
        turning = true;
        ++bounces;
      }
    } else if (r.robot.motion.isDone()) {
      REQUIRE(r.robot.motion.drive(5.0f, 0.0f, legS) == Status::Ok);
      turning = false;
    }
  }
  const double blockedS = (r.world.blockedSteps() - blocked0) * r.world.stepUs() * 1e-6;
  printf("wall bounce 300 s in a 150 cm arena: %d bounces (%d after a leg ran out), %d failed turns, path %.0f cm, "
         "%.1f s pushing a wall, worst heading error on a free leg %.2f deg\n",
         bounces, legsTimedOut, failures, r.path(), blockedS, worstLegHeadingErr);
  sim::SvgPlot plot("Wall bounce, 300 s in a 1.5 m arena (virtual GNBot)", "x (cm)", "y (cm)");
  sim::PlotStyle wall;
  wall.color = "#444444";
  plot.addPath("arena", {-75, 75, 75, -75, -75}, {-75, -75, 75, 75, -75}, wall);
  plot.addPath("robot", xs(r.truth), ys(r.truth));
  CHECK(plot.write(outDir() + "/motion_wall_bounce.svg"));
  CHECK(r.truth.writeCsv(outDir() + "/motion_wall_bounce.csv"));
  CHECK(bounces >= int(durationS / legS));  // at least one bounce per leg time
  CHECK(failures == 0);
  CHECK(worstLegHeadingErr < 2.0);
}

TEST_CASE("for comparison: the speed model measured where SelfCalibration measures it") {
  // SelfCalibrationConfig::speedsRadS (0.35, 0.65, 1.0 rad/s) instead of points at the cruise
  // speed. The shapes still close (that is the gyro's work); the sizes show what the interpolation
  // between the measured speeds costs on this robot's curved response at 5 cm/s.
  const float commands[3] = {0.35f, 0.65f, 1.0f};
  double along = 0, farCorner = 0, diameter = 0;
  {
    Rig r(defaultRobot(), 1);
    r.speedCommands = commands;
    r.speedCommandCount = 3;
    r.start();
    REQUIRE(r.robot.motion.straight(100.0f, 5.0f) == Status::Ok);
    CHECK(r.run(120) == Status::Ok);
    along = r.world.pose().xCm - 100.0;
    CHECK(fabs(r.world.pose().yCm) < 2.0);
  }
  {
    Rig r(defaultRobot(), 1);
    r.speedCommands = commands;
    r.speedCommandCount = 3;
    r.start();
    REQUIRE(r.robot.motion.square(30.0f, 5.0f) == Status::Ok);
    CHECK(r.run(120) == Status::Ok);
    CHECK(hypot(r.world.pose().xCm, r.world.pose().yCm) < 1.5);
    double best = 1e9;
    for (const sim::TruthSample& t : r.truth.samples()) {
      const double d = hypot(t.xCm - 30, t.yCm - 30);
      if (d < best) best = d, farCorner = hypot(t.xCm, t.yCm) / hypot(30.0, 30.0);
    }
  }
  {
    Rig r(defaultRobot(), 1);
    r.speedCommands = commands;
    r.speedCommandCount = 3;
    r.start();
    REQUIRE(r.robot.motion.circle(30.0f, 5.0f) == Status::Ok);
    CHECK(r.run(120) == Status::Ok);
    double cx, cy, radius;
    fitCircle(xs(r.truth), ys(r.truth), cx, cy, radius);
    diameter = 2 * radius;
    CHECK(hypot(r.world.pose().xCm, r.world.pose().yCm) < 1.5);
  }
  printf("speed points at 0.35/0.65/1.0 rad/s, seed 1: 1 m straight %+.2f cm along, square scale %.3f, circle "
         "diameter %.2f cm (%+.2f %%)\n",
         along, farCorner, diameter, (diameter / 30.0 - 1.0) * 100.0);
}
