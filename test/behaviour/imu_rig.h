// The rig the IMU behaviour tests share: the register-level MPU6050 model on a fake bus, seen by
// the driver directly or through a test's own bus wrapper (a seam that counts, records or fails
// transfers and forwards to the fake), a host clock in µs, and a world stepped at 1 ms that calls
// update() every loopUs. mark()/yawError() compare the driver's yaw change with the model's truth.
#ifndef ENCODERLESS_TEST_IMU_RIG_H
#define ENCODERLESS_TEST_IMU_RIG_H

#include <stdint.h>

#include <algorithm>
#include <functional>
#include <random>

#include "doctest_el.h"
#include "encoderless/imu/mpu6050.h"
#include "fakes/fake_i2c_bus.h"
#include "models/mpu6050_model.h"

namespace imu_rig {

using encoderless::Status;
using encoderless::fakes::FakeI2cBus;

// The seam the driver talks to: a wrapper constructed on the fake, or the fake itself.
template <typename Seam>
struct SeamOn {
  explicit SeamOn(FakeI2cBus& fake) : seam(fake) {}
  Seam seam;
};
template <>
struct SeamOn<FakeI2cBus> {
  explicit SeamOn(FakeI2cBus& fake) : seam(fake) {}
  FakeI2cBus& seam;
};

template <typename Seam = FakeI2cBus>
struct ImuRig {
  explicit ImuRig(const sim::Mpu6050Params& p = sim::Mpu6050Params(), uint32_t startUs = 1000000u,
                  uint32_t loop = 10000u)
      : chip(p), on(fake), bus(on.seam), imu(bus, p.address), now(startUs), lastUpdate(startUs), loopUs(loop) {
    fake.attach(p.address, &chip);
  }

  // Simulates `seconds` in 1 ms world steps, yaw rate rateAt(t) (deg/s, t from the call) and a
  // constant rate rxDps about X; update() every loopUs while `updating`.
  void run(double seconds, const std::function<double(double)>& rateAt, double rxDps = 0.0) {
    const long steps = long(seconds * 1000.0 + 0.5);
    for (long i = 0; i < steps; ++i) {
      chip.setTrueRatesDps(rxDps, 0, rateAt(i * 0.001));
      chip.advanceUs(1000);
      now += 1000;
      if (updating && now - lastUpdate >= loopUs) update();
    }
  }
  void run(double seconds, double rzDps, double rxDps = 0.0) {
    run(seconds, [rzDps](double) { return rzDps; }, rxDps);
  }
  void rest(double seconds) { run(seconds, 0.0); }

  // One loop call: its status is counted; with `jitter` the next loop period is 1-60 ms.
  Status update() {
    lastUpdate = now;
    const uint32_t t0 = fake.transfers();
    last = imu.update(now);
    ++updates;
    maxTransfersPerUpdate = std::max(maxTransfersPerUpdate, long(fake.transfers() - t0));
    if (last == Status::FifoOverflow) ++overflowReturns;
    if (last == Status::DeviceReset) ++resetReturns;
    if (last == Status::BusNack || last == Status::BusTimeout) ++busReturns;
    if (jitter) loopUs = 1000u * uint32_t(1 + rng() % 60);
    return last;
  }

  // Starts calibrateAtRest() and runs at rest until it ends (at most maxS).
  Status calibrate(double maxS = 40.0) {
    imu.calibrateAtRest(now);
    for (double t = 0; t < maxS && imu.isCalibrating(); t += 0.1) rest(0.1);
    return imu.calibrationStatus();
  }
  // begin, settle, calibrate: a driver that is running with a good bias.
  void start() {
    REQUIRE(imu.begin(now) == Status::Ok);
    rest(0.2);
    REQUIRE(calibrate() == Status::Ok);
  }

  // Driver yaw change minus true yaw change since mark(), deg.
  void mark() {
    y0 = imu.yawDeg();
    t0 = chip.trueYawDeg();
  }
  double yawError() const { return (imu.yawDeg() - y0) - (chip.trueYawDeg() - t0); }

  FakeI2cBus fake;
  sim::Mpu6050Model chip;
  SeamOn<Seam> on;
  Seam& bus;
  encoderless::Mpu6050<Seam> imu;
  uint32_t now, lastUpdate, loopUs;
  bool updating = true;
  bool jitter = false;
  std::mt19937 rng{7};
  Status last = Status::Ok;
  long updates = 0, overflowReturns = 0, resetReturns = 0, busReturns = 0, maxTransfersPerUpdate = 0;
  double y0 = 0, t0 = 0;
};

}  // namespace imu_rig

#endif  // ENCODERLESS_TEST_IMU_RIG_H
