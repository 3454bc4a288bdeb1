// Mpu6050 driver faults against the register-level MPU6050 model and the fake bus's fault
// injection: FIFO overflow (bit and count 1024), misalignment, NACK and bus timeout with back-off
// and re-initialisation, chip reset / sleep / lost configuration behind the driver's back, and no or
// wrong device at begin(). Every recovery must keep yaw continuous and account for the lost time.
#include "doctest_el.h"

#include <cmath>

#include "imu_rig.h"

using encoderless::Mpu6050;
using encoderless::Status;
using encoderless::fakes::FakeI2cBus;
using sim::Mpu6050Params;

namespace {
using Rig = imu_rig::ImuRig<>;  // 100 Hz loop
}  // namespace

TEST_CASE("no device: begin() fails fast with NoDevice after one transfer") {
  FakeI2cBus bus;
  Mpu6050<FakeI2cBus> imu(bus);
  CHECK(imu.begin(0) == Status::NoDevice);
  CHECK(bus.transfers() == 1);
  CHECK(imu.update(1000) == Status::NotStarted);
  CHECK(imu.beginDmp(0, reinterpret_cast<const uint8_t*>("x"), 1, encoderless::DmpFirmware::MotionApps20) ==
        Status::NoDevice);
}

TEST_CASE("wrong device, known clones, address 0x69, bus timeout at begin") {
  SUBCASE("unknown identity") {
    Mpu6050Params p;
    p.whoAmI = 0x12;
    Rig r(p);
    CHECK(r.imu.begin(r.now) == Status::WrongDevice);
    CHECK(r.imu.whoAmI() == 0x12);
    CHECK(r.chip.asleep());  // nothing was configured
    r.imu.config().acceptUnknownIdentity = true;
    CHECK(r.imu.begin(r.now) == Status::Ok);
  }
  SUBCASE("clones") {
    for (uint8_t id : {0x68, 0x98, 0x70, 0x71, 0x73}) {
      Mpu6050Params p;
      p.whoAmI = id;
      Rig r(p);
      CAPTURE(int(id));
      CHECK(r.imu.begin(r.now) == Status::Ok);
    }
  }
  SUBCASE("AD0 high") {
    Mpu6050Params p;
    p.address = 0x69;
    Rig r(p);
    Mpu6050<FakeI2cBus> wrongAddress(r.bus, 0x68);
    CHECK(wrongAddress.begin(r.now) == Status::NoDevice);
    CHECK(r.imu.begin(r.now) == Status::Ok);
    r.rest(1.0);
    CHECK(r.imu.counters().samples > 150);
  }
  SUBCASE("stuck bus") {
    Rig r;
    r.bus.failNext(1, Status::BusTimeout);
    CHECK(r.imu.begin(r.now) == Status::BusTimeout);
    CHECK(r.imu.begin(r.now) == Status::Ok);
  }
}

TEST_CASE("FIFO overflow while turning: reset, counted, gap integrated with the last rate") {
  Rig r;
  r.start();
  r.run(2.0, 30.0);
  r.mark();
  r.updating = false;  // the sketch blocks for 4 s: 1600 bytes > 1024, the FIFO overflows
  r.run(4.0, 30.0);
  r.updating = true;
  CHECK(r.chip.fifoOverflows() > 0);
  CHECK(r.imu.update(r.now) == Status::FifoOverflow);
  CHECK(r.imu.counters().fifoResets == 1);
  CHECK(r.imu.counters().lostSamples >= 790);  // 4 s at 200 Hz, less what the FIFO still held
  CHECK(r.imu.counters().lostMs >= 3950);
  r.run(2.0, 30.0);
  // 120 deg of turning happened while nothing was read; the last rate covers it.
  CHECK(std::fabs(r.yawError()) < 0.5);
  CHECK(r.imu.counters().fifoResets == 1);
}

TEST_CASE("FIFO overflow at rest: no jump in yaw") {
  Rig r;
  r.start();
  r.rest(1.0);
  r.mark();
  r.chip.injectFifoOverflow();
  r.rest(0.5);
  CHECK(r.overflowReturns == 1);
  CHECK(r.imu.counters().fifoResets == 1);
  CHECK(std::fabs(r.yawError()) < 0.01);
  CHECK(r.imu.lastError() == Status::FifoOverflow);
}

TEST_CASE("FIFO count of exactly 1024 without the overflow bit is treated as an overflow") {
  Rig r;
  r.start();
  r.updating = false;
  r.rest(0.1);
  r.chip.injectFifoGarbage(uint16_t(1024 - r.chip.fifoCount()));
  CHECK(r.chip.fifoCount() == 1024);
  CHECK((r.chip.reg(0x3A) & 0x10) == 0);
  r.updating = true;
  CHECK(r.imu.update(r.now) == Status::FifoOverflow);
  CHECK(r.chip.fifoCount() == 0);
}

TEST_CASE("misaligned FIFO (stray byte): reset instead of reading shifted samples") {
  Mpu6050Params p;
  Rig r(p);
  r.start();
  r.run(1.0, 45.0);
  r.mark();
  r.chip.injectFifoGarbage(1);
  r.run(1.0, 45.0);
  CHECK(r.imu.counters().fifoResets == 1);
  CHECK(std::fabs(r.yawError()) < 0.2);
  // With X, Y, Z in the FIFO (6-byte samples) a 2-byte stray is caught too.
  Rig r6(p);
  r6.imu.config().fifoAllAxes = true;
  r6.start();
  r6.mark();
  r6.chip.injectFifoGarbage(2);
  r6.rest(1.0);
  CHECK(r6.imu.counters().fifoResets == 1);
  CHECK(std::fabs(r6.yawError()) < 0.02);
}

TEST_CASE("one NACK: status returned and counted, short back-off, no re-initialisation") {
  Rig r;
  r.start();
  r.mark();
  r.bus.failNext(1, Status::BusNack);
  CHECK(r.imu.update(r.now) == Status::BusNack);
  CHECK(r.imu.counters().busErrors == 1);
  // Within the back-off (1 ms) update() does not touch the bus.
  const uint32_t t = r.bus.transfers();
  CHECK(r.imu.update(r.now + 500) == Status::BusNack);
  CHECK(r.bus.transfers() == t);
  r.rest(1.0);
  CHECK(r.imu.counters().reinits == 0);
  CHECK(r.imu.counters().fifoResets == 0);  // a NACK on the count read leaves the FIFO aligned
  CHECK(std::fabs(r.yawError()) < 0.01);
}

// Forwards to a FakeI2cBus but fails one chosen transfer (counted from arm()), after letting the
// bytes of a FIFO read partly through, as a timed-out Wire read can.
struct FlakyBus {
  explicit FlakyBus(FakeI2cBus& b) : bus(b) {}
  Status read(uint8_t a, uint8_t reg, uint8_t* buf, uint8_t len) {
    if (++count == failAt) {
      bus.read(a, reg, buf, uint8_t(len / 2));  // half of it left the FIFO
      return Status::BusTimeout;
    }
    return bus.read(a, reg, buf, len);
  }
  Status write(uint8_t a, uint8_t reg, const uint8_t* buf, uint8_t len) {
    if (++count == failAt) return Status::BusTimeout;
    return bus.write(a, reg, buf, len);
  }
  void arm(uint32_t nth) {
    count = 0;
    failAt = nth;
  }
  FakeI2cBus& bus;
  uint32_t count = 0, failAt = 0;
};

TEST_CASE("a bus timeout in the middle of FIFO data: the FIFO is reset (alignment unknown)") {
  imu_rig::ImuRig<FlakyBus> r;
  REQUIRE(r.imu.begin(r.now) == Status::Ok);
  r.rest(0.5);
  r.updating = false;
  r.rest(0.2);  // 40 samples queued: 80 bytes
  r.updating = true;
  r.bus.arm(4);  // count, first 32 data bytes, second 32, then the last 16 time out half-way
  const double y0 = r.imu.yawDeg();
  CHECK(r.update() == Status::BusTimeout);
  CHECK(r.imu.counters().samples > 0);
  r.rest(0.5);
  CHECK(r.imu.counters().fifoResets == 1);
  CHECK(r.imu.counters().busErrors == 1);
  CHECK(r.imu.counters().reinits == 0);
  CHECK(std::fabs(r.imu.yawDeg() - y0) < 0.5);  // uncalibrated, but no jump from shifted bytes
  // ...whereas a NACK before any byte of the current sample moved keeps the FIFO.
  r.updating = false;
  r.rest(0.2);
  r.updating = true;
  r.bus.failAt = 0;
  r.fake.failNext(1, Status::BusNack);
  CHECK(r.update() == Status::BusNack);
  r.rest(0.5);
  CHECK(r.imu.counters().fifoResets == 1);
}

TEST_CASE("repeated failures: bounded retries with back-off, then re-initialisation; yaw accounted") {
  Rig r;
  r.start();
  r.run(1.0, 20.0);
  r.mark();
  r.bus.failAlways(Status::BusTimeout);
  const uint32_t t0 = r.bus.transfers();
  const long u0 = r.updates;
  r.run(2.0, 20.0);  // 200 update() calls at 100 Hz
  const uint32_t attempts = r.bus.transfers() - t0;
  MESSAGE("bus down for 2 s: " << attempts << " transfers attempted in " << (r.updates - u0) << " updates");
  CHECK(attempts < 30);  // back-off: 1, 2, 4 ... 128 ms
  CHECK(r.busReturns > 150);
  r.bus.clearFaults();
  r.run(1.0, 20.0);
  CHECK(r.imu.counters().reinits == 1);
  CHECK(r.resetReturns == 1);
  CHECK(r.imu.isReady());
  // 2 s + settle of turning at 20 deg/s without data, integrated with the last rate.
  CHECK(std::fabs(r.yawError()) < 0.5);
  r.run(1.0, 20.0);
  CHECK(r.imu.rateDps() == doctest::Approx(20.0).epsilon(0.02));
}

TEST_CASE("chip reset behind our back: detected from missing data, re-initialised, yaw continuous") {
  Rig r;
  r.start();
  r.run(1.0, 10.0);
  r.mark();
  r.chip.injectChipReset();
  r.run(0.2, 10.0);
  CHECK(r.imu.counters().reinits == 1);
  CHECK(r.resetReturns == 1);
  CHECK(r.chip.reg(0x6B) == 0x03);  // awake again on the PLL
  CHECK(r.chip.reg(0x19) == 4);
  r.run(2.0, 10.0);
  CHECK(r.imu.isReady());
  CHECK(std::fabs(r.yawError()) < 0.2);
  CHECK(r.imu.counters().lostMs >= 50);
}

TEST_CASE("chip put to sleep behind our back: detected and woken") {
  Rig r;
  r.start();
  r.mark();
  r.chip.injectSleep();
  r.rest(0.3);
  CHECK(r.imu.counters().reinits == 1);
  CHECK(!r.chip.asleep());
  r.rest(1.0);
  CHECK(r.imu.counters().samples > 0);
  CHECK(std::fabs(r.yawError()) < 0.02);
}

TEST_CASE("configuration changed behind our back while data flows: found by the periodic check") {
  Rig r;
  r.start();
  r.rest(0.5);
  const uint8_t div = 9;  // someone sets 100 Hz: integrating with 5 ms would halve every angle
  REQUIRE(r.bus.write(0x68, 0x19, &div, 1) == Status::Ok);
  r.rest(1.1);
  CHECK(r.imu.counters().reinits == 1);
  CHECK(r.chip.reg(0x19) == 4);
}

TEST_CASE("micros() wrap during operation is harmless") {
  Mpu6050Params p;
  Rig r(p, 0xFFFFFFFFu - 3000000u);  // wraps 3 s in
  r.start();
  r.mark();
  r.run(10.0, 36.0);
  CHECK(std::fabs(r.yawError()) < 0.5);
  CHECK(r.imu.counters().reinits == 0);
  CHECK(r.imu.counters().fifoResets == 0);
}
