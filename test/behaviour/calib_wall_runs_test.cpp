// Step E's wall runs against the world's truth: each run's measured speed (the IR distance's
// slope over the stretch) next to the robot's true steady speed at that run's command, over
// seeds and the four robots of the main job. A run that starts inside the stretch (the away runs
// start near the wall) leaves out only the wheels' start-up, and an away run's fit ends where
// the run stops, not at the first reading that read long.
#include "calib_rig.h"

using namespace encoderless;
using calibrig::Rig;
using calibrig::SimRobot;
using calibrig::trueSpeed;

TEST_CASE("wall runs: each run's speed against the true steady speed, 6 seeds x 4 robots") {
  double sum2 = 0;
  int n = 0;
  for (const char* name : {"gnbot", "bigger_left_wheel", "bigger_right_wheel", "foam"}) {
    const sim::RobotConfig cfg = simseams::robotFile(name);
    for (uint32_t seed = 1; seed <= 6; ++seed) {
      Rig rig(cfg, seed, 20.0);
      const SelfCalibrationConfig cc;
      SelfCalibration<SimRobot> cal(rig.robot, cc);
      cal.begin(rig.now(), rig.rec);
      Status s = Status::Busy;
      for (double t = 0; t < 120 && s == Status::Busy; t += 0.005) {
        rig.world.advanceBy(5000);
        s = cal.update(rig.now());
      }
      INFO(name << " seed " << seed);
      REQUIRE(s == Status::Ok);
      const ServoMap lm = servoMapFromCalibration(rig.rec.servo[kLeftMotor][kForward], rig.rec.servo[kLeftMotor][kBackward]);
      const ServoMap rm = servoMapFromCalibration(rig.rec.servo[kRightMotor][kForward], rig.rec.servo[kRightMotor][kBackward]);
      for (uint8_t i = 0; i < cc.speedCount; ++i)
        for (bool backward : {false, true}) {
          const float c = cal.runCommandRadS(i);
          const double truth = trueSpeed(cfg, lm, rm, backward ? -c : c);
          const double e = cal.runSpeedCmS(backward, i) / truth - 1.0;
          printf("%-18s seed %u %s %.2f rad/s: run %.3f true %.3f cm/s (%+.2f %%)\n", name, seed,
                 backward ? "away  " : "toward", double(c), double(cal.runSpeedCmS(backward, i)), truth, 100 * e);
          sum2 += e * e;
          ++n;
        }
    }
  }
  // A 1 m line inherits its run's scale error (1 % = 1 cm/m), and the line target at 2-6 cm/s is
  // 3 cm/m; the runs are one per direction and speed, so their RMS over seeds is what a line sees.
  const double rms = sqrt(sum2 / n);
  printf("wall runs: RMS %.2f %% over %d runs\n", 100 * rms, n);
  CHECK(rms < 0.03);
}
