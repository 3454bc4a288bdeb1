// The virtual GNBot in front of a wall for the self-calibration behaviour tests: the library's
// Robot on the world's seams, a calibration run to its end (or to a given step), and the world's
// true rates and speeds to judge what it learned.
#ifndef ENCODERLESS_TEST_CALIB_RIG_H
#define ENCODERLESS_TEST_CALIB_RIG_H

#include <math.h>
#include <stdio.h>

#include <string>

#include "doctest_el.h"
#include "encoderless/calib/self_calibration.h"
#include "encoderless/robot.h"
#include "sim_seams.h"

namespace calibrig {

using namespace encoderless;
using simseams::SimAnalog;
using simseams::SimServo;

typedef Robot<fakes::FakeI2cBus, SimServo, SimServo, SimAnalog> SimRobot;

// Collects what printFailure() prints (the Print calls it makes).
struct TextOut {
  std::string text;
  void print(const char* s) { text += s; }
  void print(unsigned v) { text += std::to_string(v); }
  void print(int v) { text += std::to_string(v); }
  void print(char c) { text += c; }
  void print(float v, int digits) {
    char b[32];
    snprintf(b, sizeof b, "%.*f", digits, double(v));
    text += b;
  }
};

struct Rig {
  sim::World world;
  SimServo left, right;
  SimAnalog ir;
  SimRobot robot;
  CalibrationRecord rec = CalibrationRecord::defaults();

  Rig(const sim::RobotConfig& cfg, uint32_t seed, double wallCm, double angleDeg = 0.0)
      : world(cfg, seed), left{&world, sim::Side::Left}, right{&world, sim::Side::Right}, ir{&world},
        robot(world.i2c(), left, right, ir) {
    sim::Pose p;
    p.headingRad = angleDeg * M_PI / 180.0;
    world.setPose(p);
    // The wall: wallCm in front of the IR sensor (mounted ahead of the axle).
    const double x = wallCm + cfg.ir.mountXCm;
    if (wallCm > 0) world.addWall({x, -200}, {x, 200});
    // A user who ran examples/IrSensorFit has this sensor's own K and C in the record.
    rec.irKVoltCm = float(cfg.ir.kVcm);
    rec.irCVolt = float(cfg.ir.cV);
    REQUIRE(robot.begin(now()) == Status::Ok);
    robot.ir.setModel(SharpIrModel(rec.irKVoltCm, rec.irCVolt));
  }
  uint32_t now() const { return uint32_t(world.nowUs()); }

  // Runs the calibration, its update() every loopUs (a 200 Hz loop by default), until it ends,
  // reaches step `until` (Busy is then returned) or maxS simulated seconds pass.
  Status calibrate(const SelfCalibrationConfig& cfg, double maxS = 200, uint32_t loopUs = 5000,
                   CalibStep until = CalibStep::Done) {
    SelfCalibration<SimRobot> cal(robot, cfg);
    cal.begin(now(), rec);
    Status s = Status::Busy;
    CalibStep last = CalibStep::Idle;
    for (double t = 0; t < maxS && s == Status::Busy && last != until; t += 1e-6 * loopUs) {
      world.advanceBy(loopUs);
      s = cal.update(now());
      if (cal.step() != last) {
        last = cal.step();
        if (!quiet) printf("  %6.2f s  %s\n", cal.elapsedSeconds(now()), toString(last));
      }
    }
    step = cal.failedStep();
    if (!quiet) printf("  gyro scale: %u sightings, %.2f deg for 360; scale %.4f\n", cal.scaleSightings(), cal.scaleMeasuredDeg(),
           rec.gyroScale);
    durationS = cal.elapsedSeconds(now());
    failedMotor = cal.failedMotor();
    TextOut t;
    cal.printFailure(t);
    failure = t.text;
    return s;
  }
  bool quiet = false;  ///< calibrate() prints nothing
  CalibStep step = CalibStep::Idle;
  double durationS = 0;
  uint8_t failedMotor = 0xFF;
  std::string failure;  // printFailure()'s line
};

// The world's true yaw-rate contribution of one wheel at a pulse (steady state), rad/s.
inline double trueRate(const sim::RobotConfig& cfg, sim::Side side, uint16_t pulse) {
  sim::World w(cfg, 5);
  w.setImuEnabled(false);
  w.servoWrite(side, pulse);
  w.advanceBy(1500000);
  const double a = w.pose().headingRad;
  w.advanceBy(1000000);
  return w.pose().headingRad - a;
}

// The world's true steady speed (cm/s) at a forward command (rad/s per wheel) through the maps,
// without the floor's random slip.
inline double trueSpeed(sim::RobotConfig cfg, const ServoMap& lm, const ServoMap& rm, float commandRadS) {
  cfg.surface.slip = 0;
  sim::World w(cfg, 5);
  w.setImuEnabled(false);
  const MixResult m = mixRates(lm, rm, commandRadS, 0.0f);
  w.servoWrite(sim::Side::Left, lm.toPulse(m.leftRadS).pulseUs);
  w.servoWrite(sim::Side::Right, rm.toPulse(m.rightRadS).pulseUs);
  w.advanceBy(1000000);
  const double a = w.pathLengthCm();
  w.advanceBy(2000000);
  return (w.pathLengthCm() - a) / 2.0;
}

}  // namespace calibrig

#endif  // ENCODERLESS_TEST_CALIB_RIG_H
