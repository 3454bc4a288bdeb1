// Mpu6050 driver, raw-gyro mode, against the register-level MPU6050 model of the virtual robot:
// static drift after calibration, ten full turns with and without a sensitivity error, integration
// on the chip's clock whatever the loop does, and the bus traffic per update.
#include "doctest_el.h"

#include <cmath>
#include <functional>

#include "imu_rig.h"

using encoderless::Status;
using sim::Mpu6050Params;

namespace {

// The shared rig with the thesis's 50 Hz control loop.
struct Rig : imu_rig::ImuRig<> {
  explicit Rig(const Mpu6050Params& p) : ImuRig(p, 1000000u, 20000u) {}
};

// Trapezoidal turn of totalDeg at peakDps with 0.5 s ramps; returns its duration.
std::function<double(double)> turnProfile(double totalDeg, double peakDps, double* durationS) {
  const double ramp = 0.5;
  const double sign = totalDeg < 0 ? -1 : 1;
  const double hold = std::fabs(totalDeg) / peakDps - ramp;  // area = peak * (hold + ramp)
  *durationS = hold + 2 * ramp;
  return [=](double t) {
    double r;
    if (t < ramp)
      r = peakDps * t / ramp;
    else if (t < ramp + hold)
      r = peakDps;
    else if (t < 2 * ramp + hold)
      r = peakDps * (2 * ramp + hold - t) / ramp;
    else
      r = 0;
    return sign * r;
  };
}

// Relative error of the driver's yaw change over ten full turns.
double tenTurnError(const Mpu6050Params& p, float scaleCorrection, double totalDeg, bool jitter = false) {
  Rig r(p);
  REQUIRE(r.imu.begin(r.now) == Status::Ok);
  r.rest(0.2);
  REQUIRE(r.calibrate() == Status::Ok);
  r.imu.setScaleCorrection(scaleCorrection);
  r.jitter = jitter;
  const double y0 = r.imu.yawDeg(), t0 = r.chip.trueYawDeg();
  double dur = 0;
  auto profile = turnProfile(totalDeg, 90.0, &dur);
  r.run(dur, profile);
  r.rest(1.0);  // stopped; the DLPF and the FIFO have delivered everything
  const double got = r.imu.yawDeg() - y0, truth = r.chip.trueYawDeg() - t0;
  CHECK(truth == doctest::Approx(totalDeg).epsilon(0.001));
  CHECK(r.imu.counters().fifoResets == 0);
  CHECK(r.imu.counters().busErrors == 0);
  return (got - truth) / truth;
}

}  // namespace

TEST_CASE("begin: configures 200 Hz, Z gyro in the FIFO, PLL clock; samples flow after settling") {
  Mpu6050Params p;
  Rig r(p);
  CHECK(r.imu.begin(r.now) == Status::Ok);
  CHECK(r.chip.reg(0x6B) == 0x03);
  CHECK(r.chip.reg(0x19) == 4);
  CHECK(r.chip.reg(0x1A) == 2);
  CHECK(r.chip.reg(0x1B) == 0x08);
  CHECK(r.chip.reg(0x23) == 0x10);
  CHECK(r.imu.samplePeriodS() == doctest::Approx(0.005));
  CHECK(r.imu.update(r.now) == Status::Busy);
  r.rest(1.0);
  CHECK(r.imu.isReady());
  // 1 s less the 50 ms settle time, at 200 Hz.
  CHECK(r.imu.counters().samples >= 185);
  CHECK(r.imu.counters().samples <= 191);
  CHECK(r.imu.counters().lostSamples == 0);
}

TEST_CASE("static drift after calibrateAtRest is below 0.5 deg/min over 10 minutes at rest") {
  const double biasZ[] = {-15.0, -4.2, 0.8, 3.3, 9.9, 19.0};
  double worstZupt = 0, worstPlain = 0, worstResidual = 0;
  for (int zupt = 0; zupt < 2; ++zupt)
    for (int k = 0; k < 6; ++k) {
      Mpu6050Params p;
      p.seed = uint32_t(100 + k);
      p.biasDps[0] = 0.7;
      p.biasDps[1] = -1.3;
      p.biasDps[2] = biasZ[k];
      Rig r(p);
      REQUIRE(r.imu.begin(r.now) == Status::Ok);
      r.rest(0.2);
      REQUIRE(r.calibrate() == Status::Ok);
      CHECK(std::fabs(r.imu.biasDps() - biasZ[k]) < 0.02);
      r.imu.setStationary(zupt != 0);
      const double y0 = r.imu.yawDeg();
      r.rest(600.0);
      const double driftDpm = (r.imu.yawDeg() - y0) / 10.0;
      CAPTURE(zupt);
      CAPTURE(k);
      CHECK(std::fabs(driftDpm) < 0.5);
      double& worst = zupt ? worstZupt : worstPlain;
      worst = std::max(worst, std::fabs(driftDpm));
      worstResidual = std::max(worstResidual, double(r.imu.residualDriftDpm()));
      if (zupt) CHECK(r.imu.zeroRateUpdates() > 1000);
    }
  MESSAGE("10-min static drift, worst of 6 seeds: " << worstPlain << " deg/min after calibration only, "
                                                    << worstZupt << " deg/min with the zero-velocity update; "
                                                    << "reported residual (1 sigma) up to " << worstResidual
                                                    << " deg/min");
}

TEST_CASE("ten full turns: within 0.5 % without sensitivity error, both directions") {
  Mpu6050Params p;
  p.biasDps[2] = -2.5;
  const double ccw = tenTurnError(p, 1.0f, 3600.0);
  const double cw = tenTurnError(p, 1.0f, -3600.0);
  MESSAGE("ten turns, no sensitivity error: " << ccw * 100 << " % CCW, " << cw * 100 << " % CW");
  CHECK(std::fabs(ccw) < 0.005);
  CHECK(std::fabs(cw) < 0.005);
}

TEST_CASE("ten full turns with a 2 % sensitivity error: 2 % off uncorrected, within 0.5 % corrected") {
  Mpu6050Params p;
  p.biasDps[2] = 4.0;
  p.sensitivityError = 0.02;
  const double raw = tenTurnError(p, 1.0f, 3600.0);
  const double corrected = tenTurnError(p, float(1.0 / 1.02), 3600.0);
  MESSAGE("ten turns, +2 % sensitivity: " << raw * 100 << " % uncorrected, " << corrected * 100 << " % corrected");
  CHECK(raw > 0.015);
  CHECK(raw < 0.025);
  CHECK(std::fabs(corrected) < 0.005);
}

TEST_CASE("yaw uses the chip's sample period: an irregular loop (1-60 ms) gives the same result") {
  Mpu6050Params p;
  p.biasDps[2] = 1.0;
  const double e = tenTurnError(p, 1.0f, 3600.0, true);
  MESSAGE("ten turns with a 1-60 ms random loop period: " << e * 100 << " %");
  CHECK(std::fabs(e) < 0.005);
}

TEST_CASE("yaw is continuous, CCW positive, and rateDps follows the turn") {
  Mpu6050Params p;
  Rig r(p);
  REQUIRE(r.imu.begin(r.now) == Status::Ok);
  r.rest(0.2);
  REQUIRE(r.calibrate() == Status::Ok);
  r.run(3.0, [](double) { return 60.0; });
  CHECK(r.imu.rateDps() == doctest::Approx(60.0).epsilon(0.02));
  r.run(5.0, [](double) { return 60.0; });
  CHECK(r.imu.yawDeg() > 470.0);  // 480 deg: no wrap at 180 or 360
  r.imu.setYawDeg(0.0f);
  r.rest(1.0);
  CHECK(r.imu.yawDeg() > 0.0f);  // the DLPF tail of the turn still arrives after setYawDeg
  CHECK(r.imu.yawDeg() < 1.0f);
  CHECK(std::fabs(r.imu.rateDps()) < 0.5);
}

TEST_CASE("bytes and transfers per update, and the per-update bound") {
  Mpu6050Params p;
  Rig r(p);
  REQUIRE(r.imu.begin(r.now) == Status::Ok);
  r.rest(1.0);
  const uint32_t b0 = r.bus.bytesRead(), t0 = r.bus.transfers();
  const long u0 = r.updates;
  r.rest(10.0);
  const double bytesPer = double(r.bus.bytesRead() - b0) / double(r.updates - u0);
  const double transfersPer = double(r.bus.transfers() - t0) / double(r.updates - u0);
  MESSAGE("50 Hz loop, 200 Hz Z-gyro FIFO: " << bytesPer << " bytes read and " << transfersPer
                                             << " transfers per update()");
  // 4 samples of 2 bytes + count (2), plus a config check (5 bytes) every second; INT_STATUS is
  // read only when the count nears 512.
  CHECK(bytesPer < 11.0);
  CHECK(transfersPer < 2.2);
  // A long stall: each update reads at most maxFifoBytesPerUpdate (128) FIFO bytes.
  r.loopUs = 2000000;  // 2 s without an update: 800 bytes queue up
  r.rest(2.0);
  const uint32_t before = r.bus.bytesRead(), tr = r.bus.transfers();
  CHECK(r.imu.update(r.now) == Status::Ok);
  CHECK(r.bus.bytesRead() - before <= 128u + 3u);
  CHECK(r.bus.transfers() - tr <= 6u);
  CHECK(r.chip.fifoCount() > 500);  // 800 queued, two updates of 128 bytes so far
  // ...and catches up over the following calls without losing samples.
  r.loopUs = 5000;
  r.rest(1.0);
  CHECK(r.chip.fifoCount() < 10);
  CHECK(r.imu.counters().fifoResets == 0);
}

TEST_CASE("a busy loop skips the bus while no sample can be due, and still reads every sample at once") {
  Mpu6050Params p;
  Rig r(p);
  r.loopUs = 1000;  // the world's step: the fastest loop this rig has
  REQUIRE(r.imu.begin(r.now) == Status::Ok);
  r.rest(0.5);
  const uint32_t t0 = r.bus.transfers();
  const uint32_t s0 = r.imu.counters().samples;
  int waiting = 0;
  for (int i = 0; i < 2000; ++i) {
    r.run(0.001, [](double) { return 30.0; });
    if (r.chip.fifoCount() > 0) ++waiting;  // a sample the update just after its arrival left unread
  }
  const double perSample = double(r.bus.transfers() - t0) / double(r.imu.counters().samples - s0);
  MESSAGE("1 ms loop: " << perSample << " transfers per 5 ms sample (5 updates)");
  CHECK(waiting == 0);
  // The count read that finds the sample, its data, and one early count read: 6 without the hold.
  CHECK(perSample < 3.2);
  CHECK(r.imu.counters().samples - s0 >= 399);
}

TEST_CASE("calibrateAtRest restarts when the robot is bumped and reports Moved if it never rests") {
  Mpu6050Params p;
  p.biasDps[2] = 2.0;
  {
    Rig r(p);
    REQUIRE(r.imu.begin(r.now) == Status::Ok);
    r.rest(0.2);
    r.imu.calibrateAtRest(r.now);
    r.rest(3.0);
    r.run(0.3, [](double) { return 20.0; });  // a 6 deg nudge
    for (double t = 0; t < 40 && r.imu.isCalibrating(); t += 0.1) r.rest(0.1);
    CHECK(r.imu.calibrationStatus() == Status::Ok);
    CHECK(std::fabs(r.imu.biasDps() - 2.0) < 0.02);
  }
  {
    Rig r(p);
    REQUIRE(r.imu.begin(r.now) == Status::Ok);
    r.rest(0.2);
    r.imu.calibrateAtRest(r.now);
    // Wobbling back and forth the whole time.
    r.run(35.0, [](double t) { return 15.0 * std::sin(2 * M_PI * 0.5 * t); });
    CHECK(r.imu.calibrationStatus() == Status::Moved);
  }
  {
    // A slow push (a fraction of a degree per second, changing) is seen in the segment means.
    Rig r(p);
    REQUIRE(r.imu.begin(r.now) == Status::Ok);
    r.rest(0.2);
    r.imu.calibrateAtRest(r.now);
    r.run(35.0, [](double t) { return std::fmod(t, 4.0) < 2.0 ? 0.4 : 0.0; });
    CHECK(r.imu.calibrationStatus() == Status::Moved);
  }
}

TEST_CASE("the zero-velocity update follows a drifting bias, and ignores a robot that is pushed") {
  Mpu6050Params p;
  p.biasDps[2] = 1.0;
  p.biasDriftDpsPerSqrtS = 0.003;  // 30x the default: the bias wanders ~0.07 deg/s in 10 min
  Rig r(p);
  REQUIRE(r.imu.begin(r.now) == Status::Ok);
  r.rest(0.2);
  REQUIRE(r.calibrate() == Status::Ok);
  r.imu.setStationary(true);
  r.rest(600.0);
  CHECK(std::fabs(r.imu.biasDps() - r.chip.trueBiasDps(2)) < 0.01);
  // Told "stationary" while something turns it at 5 deg/s: the bias must not follow.
  const float before = r.imu.biasDps();
  r.run(20.0, [](double) { return 5.0; });
  CHECK(std::fabs(r.imu.biasDps() - before) < 0.01);
}

TEST_CASE("the zero-velocity update ignores the first 0.5 s of every stop, whatever the previous one left") {
  Mpu6050Params p;
  p.biasDps[2] = 1.0;
  Rig r(p);
  r.loopUs = 5000;
  REQUIRE(r.imu.begin(r.now) == Status::Ok);
  r.rest(0.2);
  REQUIRE(r.calibrate() == Status::Ok);
  r.imu.setStationary(true);
  r.rest(0.75);  // the settle block and half a block
  CHECK(r.imu.zeroRateUpdates() == 0);
  r.imu.setStationary(false);
  r.run(1.0, [](double) { return 30.0; });
  r.imu.setStationary(true);  // still coasting slowly: these must not be used
  r.run(0.9, [](double) { return 0.3; });
  CHECK(r.imu.zeroRateUpdates() == 0);
  r.rest(0.2);
  CHECK(r.imu.zeroRateUpdates() == 1);  // settle 0.5 s, then the first block
}
