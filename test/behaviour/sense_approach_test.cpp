// Approach speed in the virtual robot (extras/sim World): the simulated GNBot drives straight at a
// wall at a constant speed; its simulated Sharp ranger is read through SharpIr (AnalogInput seam
// over the world's ADC), checked by FoldBackGuard, and ApproachSpeed estimates the speed. The
// truth is the world's own linear speed over the estimate's window (the wall is perpendicular to
// the path, so approach speed = linear speed x cos(heading), heading checked to stay ~0).
//
// Like a user, the test first fits the IR model to this robot's sensor with the two-point method
// (robot placed at 10 and 40 cm, median of 5 s of filtered readings at each), then estimates the
// speed over the stretch 38-11.5 cm of each run (the thesis's most sensitive range, 10-40 cm).
// Status has its own toString() (found by ADL, returns a C string) that doctest's unqualified
// call would pick and fail on; a qualified call prints statuses as their numbers (core/status.h).
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "encoderless/sense/approach_speed.h"
#include "encoderless/sense/fold_back_guard.h"
#include "encoderless/sense/sharp_ir.h"
#include "encoderless/sense/sharp_ir_fit.h"
#include "world.h"

using namespace encoderless;

namespace {

/// The AnalogInput seam on the world's IR channel (what the native analogRead does).
struct WorldAnalog {
  sim::World& w;
  uint16_t readRaw() { return w.irAdc(); }
  uint16_t maxRaw() const { return 1023; }
  float referenceVolts() const { return 5.0f; }
};

constexpr double kWallXCm = 200.0;
constexpr float kEnterCm = 38.0f;
/// Seconds of readings per calibration distance, as examples/IrSensorFit takes them.
constexpr uint32_t kCalibrationUs = 5000000;

/// The default virtual robot with the right servo mounted mirrored (as on a real GNBot), gyro off.
sim::RobotConfig robot() {
  sim::RobotConfig c;
  c.gyroEnabled = false;
  c.left.mount = +1;
  c.right.mount = -1;
  return c;
}

/// Places the robot so that its IR lens is sensorCm from the wall at x = kWallXCm, facing it.
void placeAt(sim::World& w, double sensorCm) {
  sim::Pose p;
  p.xCm = kWallXCm - sensorCm - w.robot().ir.mountXCm;
  p.yCm = 0;
  p.headingRad = 0;
  w.setPose(p);
}

/// Median of the filtered reader's volts over durationUs with the robot standing still.
float medianVolts(sim::World& w, SharpIr<WorldAnalog>& ir, uint32_t durationUs) {
  std::vector<float> v;
  const uint64_t end = w.nowUs() + durationUs;
  while (w.nowUs() < end) {
    w.advanceBy(1000);
    if (ir.update(uint32_t(w.nowUs())) && ir.status() != Status::NoData) v.push_back(ir.volts());
  }
  REQUIRE(v.size() > 10);
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Pulses (left, right) for a straight forward run: the same offset past each dead-band edge,
/// short pulses on the left, long on the right (mirrored mount).
struct Drive {
  uint16_t left, right;
};
Drive driveFor(int offsetUs) {
  const sim::RobotConfig c = robot();
  return Drive{uint16_t(c.left.deadLowUs - offsetUs), uint16_t(c.right.deadHighUs + offsetUs)};
}
/// The same, backward.
Drive reverseFor(int offsetUs) {
  const sim::RobotConfig c = robot();
  return Drive{uint16_t(c.left.deadHighUs + offsetUs), uint16_t(c.right.deadLowUs - offsetUs)};
}

/// Steady linear speed of the robot for a pulse offset, cm/s (measured in an empty world).
double steadySpeed(int offsetUs) {
  sim::World w(robot(), 3);
  const Drive d = driveFor(offsetUs);
  w.servoWrite(sim::Side::Left, d.left);
  w.servoWrite(sim::Side::Right, d.right);
  w.advanceTo(1500000);
  return w.linearSpeedCmS();
}

/// The smallest pulse offset whose steady speed reaches targetCmS.
int offsetFor(double targetCmS) {
  int lo = 1, hi = 400;
  REQUIRE(steadySpeed(hi) >= targetCmS);
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (steadySpeed(mid) >= targetCmS) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

struct RunResult {
  Status status;  // of the last window, the one reported
  float estimateCmS, stdErrCmS, residualRmsCm;
  uint8_t points;
  float spanS;
  double trueCmS, maxHeadingDeg;
};

/// Drives from 60 cm at the wall with a constant pulse pair until the lens is 11 cm from it, and
/// returns the estimate of the last window (the stretch from kEnterCm to 11.5 cm), with the truth
/// over that window. expectedCmS sets the bin length so that 30 bins cover the stretch.
RunResult approach(sim::World& w, SharpIr<WorldAnalog>& ir, const Drive& d, double expectedCmS) {
  placeAt(w, 60.0);
  ir.begin(uint32_t(w.nowUs()));
  FoldBackGuard guard;
  ApproachSpeed<32> speed;
  const uint32_t binUs = uint32_t((kEnterCm - 11.5) / expectedCmS / 30.0 * 1e6);
  speed.setBinUs(binUs);
  speed.setWindowUs(64u * binUs);  // holds the whole stretch (~30 bins), with room for a slow run
  // Readings count from the first one inside kEnterCm on, whatever they read (see the pitfall in
  // approach_speed.h), until the first one below 11.5 cm.
  speed.setStretch(11.5f, kEnterCm, WallMotion::Toward);
  w.servoWrite(sim::Side::Left, d.left);
  w.servoWrite(sim::Side::Right, d.right);
  struct Truth {
    uint32_t tUs;
    double speedCmS;
  };
  std::vector<Truth> truth;
  RunResult r{};
  r.status = Status::NoData;
  double maxHeading = 0;
  while (w.irBeam().distanceCm > 11.0) {
    w.advanceBy(1000);
    const uint32_t now = uint32_t(w.nowUs());
    truth.push_back(Truth{now, w.linearSpeedCmS() * std::cos(w.pose().headingRad)});
    maxHeading = std::max(maxHeading, std::fabs(w.pose().headingRad) * 57.29577951308232);
    if (!ir.update(now) || ir.status() == Status::NoData) continue;
    const Status s = guard.update(ir.status(), ir.distanceCm(), WallMotion::Toward);
    if (!speed.add(ir.timeUs(), ir.distanceCm(), s == Status::Ok)) continue;
    r.status = speed.status();
    r.estimateCmS = float(speed.status() == Status::Ok ? speed.approachSpeedCmPerS() : NAN);
    r.stdErrCmS = speed.slopeStdErrCmPerS();
    r.residualRmsCm = speed.residualRmsCm();
    r.points = speed.validPoints();
    r.spanS = speed.spanS();
    // Truth: the mean speed over the stretch of time the window's bins cover.
    const uint32_t end = ir.timeUs(), start = end - uint32_t(double(r.spanS) * 1e6);
    double sum = 0;
    int n = 0;
    for (const Truth& t : truth)
      if (int32_t(t.tUs - start) >= 0 && int32_t(end - t.tUs) >= 0) sum += t.speedCmS, ++n;
    r.trueCmS = n ? sum / n : NAN;
  }
  w.servoStop(sim::Side::Left);
  w.servoStop(sim::Side::Right);
  w.advanceBy(200000);
  r.maxHeadingDeg = maxHeading;
  return r;
}

/// The user's one-time IR fit (examples/IrSensorFit does the same on a robot): two-point, robot
/// placed with the lens at 10 and 40 cm, median of calUs of filtered readings at each.
SharpIrModel fitIr(sim::World& w, SharpIr<WorldAnalog>& ir, uint32_t calUs) {
  placeAt(w, 10.0);
  ir.begin(uint32_t(w.nowUs()));
  const float v10 = medianVolts(w, ir, calUs);
  placeAt(w, 40.0);
  ir.begin(uint32_t(w.nowUs()));
  const float v40 = medianVolts(w, ir, calUs);
  SharpIrModel model;
  REQUIRE(fitSharpTwoPoint(10.0f, v10, 40.0f, v40, model) == Status::Ok);
  return model;
}

}  // namespace

// The thesis's step E measured each speed four times and averaged; that mean is the estimate
// checked against 3 %. Each single run is reported too (its error is mostly the sensor noise at
// 25-38 cm: ~1-2 % at 10 cm/s, where the stretch lasts 2.7 s) and must end with an accepted window.
TEST_CASE("approach speed from the simulated Sharp is within 3 % of the true speed at 3-10 cm/s") {
  sim::World w(robot(), 11);
  w.addWall(sim::Vec2{kWallXCm, -200.0}, sim::Vec2{kWallXCm, 200.0});
  WorldAnalog adc{w};
  SharpIr<WorldAnalog> ir(adc);
  ir.setModel(fitIr(w, ir, kCalibrationUs));
  MESSAGE("IR fit in the sim: K = " << ir.model().kVoltCm() << " V cm, C = " << ir.model().cVolts()
                                    << " V (sensor: K = " << w.robot().ir.kVcm << ", C = " << w.robot().ir.cV
                                    << ")");
  for (double target : {3.0, 5.0, 7.5, 10.0}) {
    CAPTURE(target);
    const Drive d = driveFor(offsetFor(target));
    double sumEst = 0, sumTrue = 0;
    for (int run = 0; run < 4; ++run) {
      CAPTURE(run);
      const RunResult r = approach(w, ir, d, target);
      char line[220];
      std::snprintf(line, sizeof line,
                    "%.1f cm/s run %d: true %.3f cm/s, estimate %.3f cm/s (%+.2f %%), std err %.3f cm/s, "
                    "residual rms %.2f cm, %u bins over %.1f s, max heading %.2f deg",
                    target, run, r.trueCmS, double(r.estimateCmS), 100.0 * (r.estimateCmS - r.trueCmS) / r.trueCmS,
                    double(r.stdErrCmS), double(r.residualRmsCm), unsigned(r.points), double(r.spanS),
                    r.maxHeadingDeg);
      MESSAGE(line);
      REQUIRE(r.status == Status::Ok);
      CHECK(r.maxHeadingDeg < 1.0);  // straight at the wall: approach speed = linear speed
      CHECK(r.trueCmS >= 2.9);
      CHECK(r.trueCmS <= 10.5);
      sumEst += r.estimateCmS;
      sumTrue += r.trueCmS;
    }
    const double errPct = 100.0 * (sumEst - sumTrue) / sumTrue;
    MESSAGE(target << " cm/s: mean of 4 runs " << sumEst / 4 << " cm/s against " << sumTrue / 4
                   << " cm/s true: " << errPct << " %");
    CHECK(std::fabs(errPct) <= 3.0);
  }
}

// Fold-back in the virtual robot: it drives into the wall until its body touches (the lens is then
// bodyRadius - mountX = 2 cm from the wall, where the sensor reads like 11-12 cm), waits, and backs
// off. SharpIr alone takes the fold-back readings as distances; FoldBackGuard, told the direction
// of motion, flags them, and lets readings through again once the robot has backed past the peak.
TEST_CASE("fold-back at the wall: flagged by FoldBackGuard, not by a single reading") {
  sim::World w(robot(), 5);
  w.addWall(sim::Vec2{kWallXCm, -200.0}, sim::Vec2{kWallXCm, 200.0});
  WorldAnalog adc{w};
  SharpIr<WorldAnalog> ir(adc);
  ir.setModel(fitIr(w, ir, kCalibrationUs));
  placeAt(w, 25.0);
  ir.begin(uint32_t(w.nowUs()));
  FoldBackGuard guard;
  const int offset = offsetFor(3.0);
  int okButFolded = 0, guardedFolded = 0, guardOkFolded = 0, okInRange = 0, guardOkInRange = 0;
  float foldedMinCm = 1e9f, foldedMaxCm = 0.0f;  // what SharpIr alone reported there
  // Drive with d (nullptr: servos stopped) for durationUs, telling the guard the motion m.
  auto phase = [&](const Drive* d, WallMotion m, uint64_t durationUs) {
    if (d) {
      w.servoWrite(sim::Side::Left, d->left);
      w.servoWrite(sim::Side::Right, d->right);
    } else {
      w.servoStop(sim::Side::Left);
      w.servoStop(sim::Side::Right);
    }
    const uint64_t end = w.nowUs() + durationUs;
    while (w.nowUs() < end) {
      w.advanceBy(1000);
      if (!ir.update(uint32_t(w.nowUs())) || ir.status() == Status::NoData) continue;
      const Status s = guard.update(ir.status(), ir.distanceCm(), m);
      const double trueCm = w.irBeam().distanceCm;
      if (trueCm < 5.0) {  // inside the fold-back (the peak is at 5.5 cm in this sensor)
        if (ir.status() == Status::Ok) {
          ++okButFolded;
          foldedMinCm = std::min(foldedMinCm, ir.distanceCm());
          foldedMaxCm = std::max(foldedMaxCm, ir.distanceCm());
        }
        if (s == Status::TooClose) ++guardedFolded;
        if (s == Status::Ok) ++guardOkFolded;
      } else if (trueCm > 12.0) {
        if (ir.status() == Status::Ok) ++okInRange;
        if (s == Status::Ok) ++guardOkInRange;
      }
    }
  };
  const Drive forward = driveFor(offset), backward = reverseFor(offset);
  phase(&forward, WallMotion::Toward, 10000000);  // 23 cm at 3 cm/s, then pushing
  CHECK(w.touchingWall());
  CHECK(w.irBeam().distanceCm < 3.0);
  phase(nullptr, WallMotion::StillOrUnknown, 2000000);  // stopped at the wall
  const int foldedBeforeBack = okButFolded;
  phase(&backward, WallMotion::Away, 8000000);  // back to ~25 cm
  CHECK(w.irBeam().distanceCm > 20.0);
  MESSAGE("readings inside the fold-back: " << okButFolded << " taken as distances by SharpIr alone ("
                                            << foldedMinCm << "-" << foldedMaxCm << " cm), "
                                            << guardedFolded << " flagged by the guard, " << guardOkFolded
                                            << " let through; beyond 12 cm: " << guardOkInRange << " of "
                                            << okInRange << " kept");
  CHECK(foldedBeforeBack > 50);  // the single-reading model cannot tell: this is what the guard is for
  CHECK(guardOkFolded == 0);
  CHECK(guardedFolded >= okButFolded);
  CHECK(!guard.latched());       // released after backing past the peak
  CHECK(guardOkInRange == okInRange);  // and nothing lost in the rated range
}
