// The self-calibration state machine on the virtual GNBot, placed in front of a wall: the whole
// procedure (A-E) in the default and the thesis-faithful mode, the learned parameters against the
// simulated robot's truth, and each failure with its reason.
#include "doctest_el.h"

#include <math.h>
#include <stdio.h>

#include <string>

#include "encoderless/calib/self_calibration.h"
#include "encoderless/robot.h"
#include "calib_rig.h"
#include "sim_seams.h"

using namespace encoderless;
using calibrig::Rig;
using calibrig::SimRobot;
using calibrig::TextOut;
using calibrig::trueRate;
using calibrig::trueSpeed;

TEST_CASE("default self-calibration on the virtual GNBot: all steps, true parameters") {
  const sim::RobotConfig cfg = simseams::robotFile("gnbot");
  Rig rig(cfg, 7, 20.0);
  const Status s = rig.calibrate(SelfCalibrationConfig());
  INFO("failed in step " << int(rig.step));
  REQUIRE(s == Status::Ok);
  printf("calibration: %.1f s\n", rig.durationS);
  // The target is 45 s (extras/sim/run prints it against the thesis's 92 s); a looser bound here
  // so that a slow seed does not fail the suite.
  CHECK(rig.durationS < 60.0);
  CHECK(rig.rec.stepsDone == (kStepsAll | kStepRelayTuner));
  CHECK(rig.rec.isPlausible());
  // the servo maps predict the true rates inside the linear region
  const ServoMap lm = servoMapFromCalibration(rig.rec.servo[kLeftMotor][kForward], rig.rec.servo[kLeftMotor][kBackward]);
  const ServoMap rm = servoMapFromCalibration(rig.rec.servo[kRightMotor][kForward], rig.rec.servo[kRightMotor][kBackward]);
  for (uint16_t p : {1350, 1400, 1550, 1600}) {
    const double tl = trueRate(cfg, sim::Side::Left, p), tr = trueRate(cfg, sim::Side::Right, p);
    printf("pulse %u: left map %.3f true %.3f, right map %.3f true %.3f rad/s\n", p, lm.rateAt(p), tl, rm.rateAt(p), tr);
    CHECK(lm.rateAt(p) == doctest::Approx(tl).epsilon(0.10));
    CHECK(rm.rateAt(p) == doctest::Approx(tr).epsilon(0.10));
  }
  // the speed model: forward and backward points close to the robot's true linear speed
  for (uint8_t d = 0; d < 2; ++d) {
    REQUIRE(rig.rec.speedPointCount[d] == kSpeedPointsMax);
    for (uint8_t i = 0; i < kSpeedPointsMax; ++i)
      printf("%s: %.2f rad/s -> %.2f cm/s\n", d ? "backward" : "forward", rig.rec.speed[d][i].commandRadS,
             rig.rec.speed[d][i].speedCmS);
  }
  // ... and at every command between them: the servo maps are one line per direction and the
  // servo's response is not, so the true speed bends by ~10 % over the commands (the staircase
  // of B/C saw the bends; the runs of E scale them). Truth: both wheels at the maps' pulses.
  const SpeedModel sm = speedModelFromCalibration(rig.rec);
  for (double c = 0.2; c < 0.95; c += 0.1)
    for (int dir : {1, -1}) {
      const double truth = trueSpeed(cfg, lm, rm, float(dir * c));
      printf("command %+.1f rad/s: model %.3f true %.3f cm/s\n", dir * c, fabs(sm.speedCmS(float(dir * c))), truth);
      CHECK(fabs(sm.speedCmS(float(dir * c))) == doctest::Approx(truth).epsilon(0.04));
    }
  printf("Ku %.2f Tu %.3f Kp %.3f Ki %.3f Kd %.3f\n", rig.rec.pidKu, rig.rec.pidTuS, rig.rec.pidKp, rig.rec.pidKi,
         rig.rec.pidKd);

  // Use it: 60 cm straight away from the wall and back, at the two speeds, by ground truth.
  REQUIRE(rig.robot.apply(rig.rec) == Status::Ok);
  for (float v : {3.0f, 8.0f}) {
    const sim::Pose p0 = rig.world.pose();
    rig.robot.motion.begin(rig.now(), rig.robot.yawDeg());
    REQUIRE(rig.robot.motion.straight(-50.0f, v) == Status::Ok);
    Status m = Status::Busy;
    for (int i = 0; i < 20000 && m == Status::Busy; ++i) {
      rig.world.advanceBy(5000);
      m = rig.robot.update(rig.now());
    }
    rig.world.advanceBy(500000);
    CHECK(m == Status::Ok);
    const double moved = hypot(rig.world.pose().xCm - p0.xCm, rig.world.pose().yCm - p0.yCm);
    printf("straight -50 cm at %.0f cm/s: moved %.2f cm\n", v, moved);
    // Each speed point comes from one IR run; one run's slope scatters by up to ~6 % at 10 cm/s
    // (test/behaviour/sense_approach_test.cpp, 200 seeds), so that is the honest bound here.
    CHECK(moved == doctest::Approx(50.0).epsilon(0.06));
    REQUIRE(rig.robot.motion.straight(50.0f, v) == Status::Ok);
    m = Status::Busy;
    for (int i = 0; i < 20000 && m == Status::Busy; ++i) {
      rig.world.advanceBy(5000);
      m = rig.robot.update(rig.now());
    }
    rig.world.advanceBy(500000);
    const double back = hypot(rig.world.pose().xCm - p0.xCm, rig.world.pose().yCm - p0.yCm);
    printf("and +50 cm back: %.2f cm from the start\n", back);
    CHECK(back < 3.0);  // forward and backward speeds come from separate runs: ~6 % of 50 cm
  }
}

TEST_CASE("gyro scale from two sightings when the third dip of the wall is not seen") {
  // The wall goes away once the turn has seen it twice (a person walks past, say) and comes back
  // after the step: one full turn between the two sightings still gives the scale.
  const sim::RobotConfig cfg = simseams::robotFile("gnbot");
  Rig rig(cfg, 7, 20.0);
  SelfCalibration<SimRobot> cal(rig.robot);
  cal.begin(rig.now(), rig.rec);
  const double x = 20.0 + cfg.ir.mountXCm;
  bool removed = false, back = false;
  Status s = Status::Busy;
  for (int i = 0; i < 40000 && s == Status::Busy; ++i) {
    rig.world.advanceBy(5000);
    s = cal.update(rig.now());
    if (!removed && cal.step() == CalibStep::GyroScale && cal.scaleSightings() == 2) {
      rig.world.clearWalls();
      removed = true;
    }
    if (removed && !back && cal.step() != CalibStep::GyroScale) {
      rig.world.addWall({x, -200}, {x, 200});
      back = true;
    }
  }
  REQUIRE(removed);
  CHECK(s == Status::Ok);
  CHECK(cal.scaleSightings() == 2);
  // the simulated gyro reads 1 % high; the correction is 1/1.01 (one turn: about twice the scatter
  // of two)
  printf("two sightings: %.2f deg for 360, scale %.4f\n", cal.scaleMeasuredDeg(), rig.rec.gyroScale);
  CHECK(rig.rec.gyroScale == doctest::Approx(1.0 / (1.0 + cfg.gyro.sensitivityError)).epsilon(0.004));
}

TEST_CASE("thesis-faithful self-calibration also completes, more slowly") {
  const sim::RobotConfig cfg = simseams::robotFile("gnbot");
  Rig rig(cfg, 7, 20.0);
  const Status s = rig.calibrate(SelfCalibrationConfig::thesis(), 300);
  INFO("failed in step " << int(rig.step));
  REQUIRE(s == Status::Ok);
  printf("thesis mode: %.1f s, speed %.2f cm/s at %.2f rad/s\n", rig.durationS, rig.rec.speed[0][0].speedCmS,
         rig.rec.speed[0][0].commandRadS);
  CHECK((rig.rec.stepsDone & kStepThesisMode) != 0);
  CHECK(rig.rec.speedPointCount[kForward] == 1);
}

TEST_CASE("pushed during the gyro step: Moved") {
  Rig rig(simseams::robotFile("gnbot"), 3, 20.0);
  SelfCalibration<SimRobot> cal(rig.robot);
  cal.begin(rig.now(), rig.rec);
  Status s = Status::Busy;
  for (int i = 0; i < 20000 && s == Status::Busy; ++i) {
    rig.world.advanceBy(5000);
    if (cal.step() == CalibStep::Gyro) {  // someone nudges the robot: its left wheel turns a little now and then
      if (i % 200 == 0) rig.world.servoWrite(sim::Side::Left, 1420);
      if (i % 200 == 40) rig.world.servoStop(sim::Side::Left);
    }
    s = cal.update(rig.now());
  }
  CHECK(s == Status::Moved);
  CHECK(cal.failedStep() == CalibStep::Gyro);
  TextOut t;
  cal.printFailure(t);
  CHECK(t.text == "robot moved during gyro calibration");
}

TEST_CASE("the gyro stops sending samples during the staircase: Timeout in step B, not a hang") {
  // The staircase's steps are timed by the gyro's samples (SelfCalibration::stairMark()).
  Rig rig(simseams::robotFile("gnbot"), 3, 20.0);
  SelfCalibration<SimRobot> cal(rig.robot);
  cal.begin(rig.now(), rig.rec);
  Status s = Status::Busy;
  int stoppedAt = -1, i = 0;
  for (; i < 20000 && s == Status::Busy; ++i) {
    rig.world.advanceBy(5000);
    s = cal.update(rig.now());
    if (stoppedAt < 0 && cal.step() == CalibStep::DeadZone && cal.fraction() > 0.05f) {
      rig.world.setImuEnabled(false);  // the chip's clock stops: no more samples
      stoppedAt = i;
    }
  }
  REQUIRE(stoppedAt >= 0);
  CHECK(s == Status::Timeout);
  CHECK(cal.failedStep() == CalibStep::DeadZone);
  CHECK((i - stoppedAt) * 5 < 1000);  // within a second (4 steps' time)
}

TEST_CASE("no wall: fails at once with NoWall and never moves") {
  Rig rig(simseams::robotFile("gnbot"), 3, -1);
  CHECK(rig.calibrate(SelfCalibrationConfig(), 20) == Status::NoWall);
  CHECK(rig.step == CalibStep::WallCheck);
  CHECK(rig.durationS < 2.0);
  CHECK(rig.world.pathLengthCm() == 0.0);
  CHECK(rig.failure == "no wall within 10-60 cm");
}

TEST_CASE("a dead left motor: NoMotion naming the left motor") {
  Rig rig(simseams::robotFile("gnbot"), 3, 20.0);
  rig.left.disconnected = true;
  CHECK(rig.calibrate(SelfCalibrationConfig(), 60) == Status::NoMotion);
  CHECK(rig.failedMotor == kLeftMotor);
  CHECK(rig.step == CalibStep::DeadZone);
  INFO(rig.failure);
  CHECK(rig.failure.find("left motor did not move up to ") == 0);
  CHECK(rig.failure.find(" us") != std::string::npos);
}
