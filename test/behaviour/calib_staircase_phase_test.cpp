// The B/C staircase's speed shape does not depend on where its pulse steps fall against the
// servos' 50 Hz frames, nor on the control loop's timing: the virtual GNBot calibrated up to the
// end of C with the servos' frames at several phases and two loop periods, its shape's points
// against the world's true rates at the same pulses.
#include "doctest_el.h"

#include <math.h>
#include <stdio.h>

#include <algorithm>

#include "calib_rig.h"

using namespace encoderless;
using calibrig::Rig;
using calibrig::trueRate;

namespace {

// The world's true yaw-rate contribution (magnitude) of one wheel at a fractional pulse: the
// line between the two whole pulses around it (the response is smooth over 1 us; a whole pulse
// would be up to 0.5 us = 0.005 rad/s off, 3 % of the slowest point).
double trueRateAt(const sim::RobotConfig& cfg, sim::Side side, float pulseUs) {
  const uint16_t lo = uint16_t(floorf(pulseUs));
  const double a = fabs(trueRate(cfg, side, lo)), b = fabs(trueRate(cfg, side, uint16_t(lo + 1)));
  return a + (double(pulseUs) - lo) * (b - a);
}

// The fractional pulse a map's line gives for a rate (ServoMap::toPulse rounds to whole us).
float pulseFor(const ServoMap& map, float omegaRadS) {
  const ServoDirection& d = omegaRadS > 0.0f ? map.positive() : map.negative();
  return d.zeroPulseUs + omegaRadS / d.topRateRadS * (d.topPulseUs - d.zeroPulseUs);
}

}  // namespace

TEST_CASE("the staircase's speed shape is the same at every servo frame phase and loop timing") {
  sim::RobotConfig base = simseams::robotFile("gnbot");
  base.surface.slip = 0;  // the truth below is slip-free; the calibration's own slip is kept off too
  // Until the gyro's scale is measured (after C), the staircase reads the gyro's rates, which are
  // this much high.
  const double gyroGain = 1.0 + base.gyro.sensitivityError;
  // A loop that calls update() every 5 ms keeps the control steps in step with the gyro's 5 ms
  // samples and the 20 ms frames; one every 1.013 ms makes them 5.065 ms apart, drifting against
  // both; one every 3 ms makes them 6 ms apart.
  const uint32_t loops[] = {5000, 1013, 3000};
  const int nLoops = int(sizeof loops / sizeof loops[0]);
  const double phases[] = {0.0, 3.3, 6.7, 10.0, 13.3, 16.7};
  const int nPhases = int(sizeof phases / sizeof phases[0]);
  // [loop][phase][direction][point]: the shape's error against the truth, %
  double err[3][6][2][kSpeedPointsMax];
  double worst = 0.0;
  for (int l = 0; l < nLoops; ++l)
    for (int p = 0; p < nPhases; ++p) {
      sim::RobotConfig cfg = base;
      cfg.left.framePhaseMs = phases[p];
      cfg.right.framePhaseMs = fmod(phases[p] + 1.5, 20.0);  // the Servo library pulses one after the other
      Rig rig(cfg, 11, 20.0);
      rig.quiet = true;
      rig.calibrate(SelfCalibrationConfig(), 60, loops[l], CalibStep::FaceWall);
      CAPTURE(loops[l]);
      CAPTURE(phases[p]);
      REQUIRE(rig.step == CalibStep::FaceWall);  // B and C done
      // Up to here the record's speed points hold the shape: the mean true rate (rad/s) the two
      // wheels give at the pulses their maps choose for each command.
      const ServoMap lm = servoMapFromCalibration(rig.rec.servo[kLeftMotor][kForward], rig.rec.servo[kLeftMotor][kBackward]);
      const ServoMap rm = servoMapFromCalibration(rig.rec.servo[kRightMotor][kForward], rig.rec.servo[kRightMotor][kBackward]);
      for (int d = 0; d < 2; ++d)
        for (uint8_t j = 0; j < kSpeedPointsMax; ++j) {
          const SpeedPoint& pt = rig.rec.speed[d][j];
          const float c = d == kForward ? pt.commandRadS : -pt.commandRadS;
          const MixResult m = mixRates(lm, rm, c, 0.0f);
          const double truth = 0.5 * gyroGain *
                               (trueRateAt(cfg, sim::Side::Left, pulseFor(lm, m.leftRadS)) +
                                trueRateAt(cfg, sim::Side::Right, pulseFor(rm, m.rightRadS)));
          err[l][p][d][j] = (double(pt.speedCmS) / truth - 1.0) * 100.0;
        }
    }
  // The slowest point lies on the servo's rounded foot, between two 10 us steps (where the line
  // between them is furthest from the curve, and where that point falls between them moves with
  // the fitted line) and where the settling added is largest (a quarter of the rate at the first
  // step; the pooled factor scatters by a few %): 3 % there, 2 % above; between the frame phases
  // at one loop timing 2 % there, 1 % above. (At fc21a03, where the settling came from one extra
  // step at the top: up to 20 % off with the 1.013 ms loop, phase spreads up to 19 % there and
  // 9 % above.)
  double worstSpread = 0.0;
  for (int d = 0; d < 2; ++d)
    for (uint8_t j = 0; j < kSpeedPointsMax; ++j) {
      printf("%s %.2f rad/s, shape error %%:", d ? "backward" : "forward ", 0.01 * (j + 1) * 100 / kSpeedPointsMax);
      CAPTURE(d);
      CAPTURE(int(j));
      const double tolerance = j == 0 ? 3.0 : 2.0;
      for (int l = 0; l < nLoops; ++l) {
        double lo = 1e9, hi = -1e9;
        for (int p = 0; p < nPhases; ++p) {
          const double e = err[l][p][d][j];
          printf(" %+5.1f", e);
          lo = std::min(lo, e);
          hi = std::max(hi, e);
          worst = std::max(worst, fabs(e));
          CAPTURE(loops[l]);
          CAPTURE(phases[p]);
          CHECK(fabs(e) <= tolerance);
        }
        printf(" |");
        CHECK(hi - lo <= tolerance - 1.0);
        worstSpread = std::max(worstSpread, hi - lo);
      }
      printf("\n");
    }
  printf("worst shape error %.1f %%, worst spread over the phases %.1f %%\n", worst, worstSpread);
}
