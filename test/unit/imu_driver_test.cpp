// Mpu6050 driver against a hand-written register fake (no simulator): the exact arithmetic of the
// raw-gyro path, the transfer sizes, and begin()'s identity checks. Builds in C++11 like a sketch.
#include "doctest_el.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "encoderless/imu/mpu6050.h"
#include "fakes/fake_i2c_bus.h"
#include "fakes/fake_mpu6050.h"

using encoderless::Mpu6050;
using encoderless::Status;
using encoderless::fakes::FakeI2cBus;
using encoderless::fakes::FakeMpu;
using encoderless::fakes::I2cDeviceModel;

namespace {

// Counts the largest single transfer.
struct SizeBus {
  explicit SizeBus(FakeI2cBus& b) : bus(b) {}
  Status read(uint8_t a, uint8_t r, uint8_t* buf, uint8_t n) {
    if (n > maxRead) maxRead = n;
    return bus.read(a, r, buf, n);
  }
  Status write(uint8_t a, uint8_t r, const uint8_t* buf, uint8_t n) { return bus.write(a, r, buf, n); }
  FakeI2cBus& bus;
  uint8_t maxRead = 0;
};

/// The common set-up: a FakeMpu at 0x68 on a fake bus, and the driver on that bus (not begun).
struct ChipOnBus {
  FakeI2cBus bus;
  FakeMpu dev;
  Mpu6050<FakeI2cBus> imu{bus};
  ChipOnBus() { bus.attach(0x68, &dev); }
};

}  // namespace

TEST_CASE("begin writes the configuration; update integrates FIFO samples with the chip period") {
  FakeI2cBus fake;
  FakeMpu dev;
  fake.attach(0x68, &dev);
  SizeBus bus(fake);
  Mpu6050<SizeBus> imu(bus);
  imu.config().sampleRateHz = 100;
  imu.config().fullScaleDps = 250;
  REQUIRE(imu.begin(0) == Status::Ok);
  CHECK(dev.regs[0x6B] == 0x03);
  CHECK(dev.regs[0x19] == 9);
  CHECK(dev.regs[0x1B] == 0x00);
  CHECK(dev.regs[0x23] == 0x10);
  CHECK(dev.regs[0x6A] == 0x40);
  CHECK(imu.samplePeriodS() == doctest::Approx(0.01f));
  CHECK(imu.update(10000) == Status::Busy);  // settling
  CHECK(imu.update(60000) == Status::NoData);
  CHECK(imu.isReady());
  // 100 samples of 131 LSB = 1 deg/s at +-250: 1 deg over 1 s of chip time, whatever the host says.
  for (int i = 0; i < 100; ++i) dev.pushSample(131);
  uint32_t t = 60000;
  for (int k = 0; k < 10; ++k) {
    t += 2000;  // the host calls fast: only the chip period counts
    imu.update(t);
  }
  CHECK(imu.counters().samples == 100);
  CHECK(imu.yawDeg() == doctest::Approx(1.0f).epsilon(1e-5));
  CHECK(bus.maxRead <= 32);
  CHECK(imu.update(t + 10000) == Status::NoData);  // empty FIFO: one count read, back at once
  for (int i = 0; i < 50; ++i) dev.pushSample(-262);  // -2 deg/s for 0.5 s
  imu.update(t + 20000);
  imu.update(t + 30000);
  CHECK(fabsf(imu.yawDeg()) < 1e-4f);
  CHECK(imu.rateDps() == doctest::Approx(-2.0f).epsilon(1e-4));
}

TEST_CASE_FIXTURE(ChipOnBus, "begin identity checks") {
  dev.regs[0x75] = 0x34;  // the 6-bit ID, not a register value any chip returns
  CHECK(imu.begin(0) == Status::WrongDevice);
  CHECK(imu.lastError() == Status::WrongDevice);
  dev.regs[0x75] = 0x98;
  CHECK(imu.begin(0) == Status::Ok);
  CHECK(imu.whoAmI() == 0x98);
  Mpu6050<FakeI2cBus> other(bus, 0x69);
  CHECK(other.begin(0) == Status::NoDevice);
  CHECK(other.address() == 0x69);
}

TEST_CASE("a device that does not keep its configuration fails begin with VerifyFailed") {
  struct Deaf : public FakeMpu {
    void writeByte(uint8_t) override { ptr = uint8_t(ptr + 1); }
  };
  FakeI2cBus bus;
  Deaf dev;
  bus.attach(0x68, &dev);
  Mpu6050<FakeI2cBus> imu(bus);
  CHECK(imu.begin(0) == Status::VerifyFailed);
  CHECK(!imu.isReady());
}

TEST_CASE_FIXTURE(ChipOnBus, "INT_STATUS overflow bit: read once the count nears 512 (MPU6500-class FIFO), not before") {
  REQUIRE(imu.begin(0) == Status::Ok);
  CHECK(imu.update(60000) == Status::NoData);
  dev.regs[0x3A] = 0x10;  // a 512-byte FIFO that overflowed holds 512 bytes
  for (int i = 0; i < 256; ++i) dev.pushSample(0);
  CHECK(imu.update(70000) == Status::FifoOverflow);
  CHECK(imu.counters().fifoResets == 1);
  CHECK(dev.fifo.empty());
  // A short FIFO cannot hide an overflow (the chip keeps it full): no INT_STATUS read for it.
  dev.regs[0x3A] = 0x10;
  for (int i = 0; i < 4; ++i) dev.pushSample(131);
  CHECK(imu.update(80000) == Status::Ok);
  CHECK(imu.counters().fifoResets == 1);
  CHECK(dev.regs[0x3A] == 0x10);
  // A full 1024-byte FIFO is an overflow by its count; the bit is read (cleared) with it.
  for (int i = 0; i < 512; ++i) dev.pushSample(0);
  CHECK(imu.update(90000) == Status::FifoOverflow);
  CHECK(dev.regs[0x3A] == 0);
  // ...so a long but legal backlog later is not taken for an overflow.
  for (int i = 0; i < 300; ++i) dev.pushSample(131);
  CHECK(imu.update(100000) == Status::Ok);
  CHECK(imu.counters().fifoResets == 2);
}

TEST_CASE_FIXTURE(ChipOnBus, "a stale INT_STATUS overflow bit from before begin() is cleared while settling") {
  dev.regs[0x3A] = 0x10;
  REQUIRE(imu.begin(0) == Status::Ok);
  CHECK(imu.update(60000) == Status::NoData);
  CHECK(dev.regs[0x3A] == 0);
  for (int i = 0; i < 300; ++i) dev.pushSample(131);
  CHECK(imu.update(70000) == Status::Ok);
  CHECK(imu.counters().fifoResets == 0);
}

TEST_CASE_FIXTURE(ChipOnBus, "the configuration check takes a call in which no sample can come, not one that reads samples or a busy one") {
  REQUIRE(imu.begin(0) == Status::Ok);
  CHECK(imu.update(10000) == Status::Busy);
  CHECK(imu.update(60000) == Status::NoData);  // running: the first check is due 1 s from here
  auto transfersOf = [&](uint32_t at, Status want) {
    const uint32_t n0 = bus.transfers();
    CHECK(imu.update(at) == want);
    return bus.transfers() - n0;
  };
  // A busy loop (a call every 100 us, every 7th busy with other work), a sample every 5 ms.
  int checks = 0, reads = 0;
  uint32_t lastCheck = 0;
  for (uint32_t t = 60100; t < 2100000; t += 100) {
    if (t % 5000 == 0) dev.pushSample(131);
    const bool spare = (t / 100) % 7 != 0;
    const size_t before = dev.fifo.size();
    const uint32_t n0 = bus.transfers();
    imu.update(t, spare);
    const uint32_t n = bus.transfers() - n0;
    const bool data = dev.fifo.size() < before;
    if (data) {
      ++reads;
      CHECK(n == 2);  // count and data: never the check's two reads with them
    } else if (n == 2) {  // the check: two reads, and no count read, where no sample can come
      ++checks;
      lastCheck = t;
      CHECK(spare);
      CHECK(dev.fifo.empty());
      CHECK(t >= 60000 + 1000000 * uint32_t(checks));           // not before it is due
      CHECK(t < 60000 + 1000000 * uint32_t(checks) + 5000 + 100);  // within a sample period
    }
  }
  CHECK(checks == 2);
  CHECK(reads >= 407);
  // A loop that never has such a call (one call per sample, each finding it) checks before its
  // read once the no-data limit overdue.
  checks = 0;
  const uint32_t t = lastCheck + 1000000;
  for (uint32_t k = 0; k < 20; ++k) {
    dev.pushSample(131);
    const uint32_t n = transfersOf(t + k * 5000, Status::Ok);
    CHECK((n == 2 || n == 4));
    if (n == 4) {
      ++checks;
      CHECK(k * 5000 >= 50000);  // noDataTimeoutMs late, no sooner
    }
  }
  CHECK(checks == 1);
}

TEST_CASE_FIXTURE(ChipOnBus, "a busy loop looks at the FIFO once per sample, right after it comes (SampleClock)") {
  REQUIRE(imu.begin(0) == Status::Ok);
  CHECK(imu.update(10000) == Status::Busy);
  CHECK(imu.update(60000) == Status::NoData);  // running, FIFO empty
  // Samples every 5,040 us (a chip 0.8 % slow), calls every 30 us; after 1 s, count transfers.
  uint32_t nextSample = 61700, transfers = 0, samples = 0, maxWaitUs = 0;
  uint32_t pushedAt = 0;
  for (uint32_t t = 60030; t < 3060000; t += 30) {
    if (t >= nextSample) {
      dev.pushSample(131);
      pushedAt = nextSample;
      nextSample += 5040;
    }
    const bool had = !dev.fifo.empty();
    const uint32_t n0 = bus.transfers();
    imu.update(t);
    if (t < 1060000) continue;
    transfers += bus.transfers() - n0;
    if (had && dev.fifo.empty()) {
      ++samples;
      if (t - pushedAt > maxWaitUs) maxWaitUs = t - pushedAt;
    }
    CHECK(dev.fifo.size() <= 2);  // never a sample left for the next period
  }
  MESSAGE("30 us loop: " << double(transfers) / samples << " transfers per sample, read at most " << maxWaitUs
                         << " us after it came");
  // A count read and a data read per sample, and an empty count read now and then (to halve or
  // check the bounds); polling from an early guess on, the old way, ~3 empty reads per sample here.
  CHECK(double(transfers) / samples < 2.1);
  CHECK(samples >= 2000000 / 5040 - 1);
  // Read within the bounds' width after it came (or one call after an empty look).
  CHECK(maxWaitUs <= encoderless::SampleClock::kSureUs + encoderless::SampleClock::kFuzzUs + 30);
}
