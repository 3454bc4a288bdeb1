// Mpu6050 driver against a hand-written register fake (no simulator): the exact arithmetic of the
// raw-gyro path, the transfer sizes, and begin()'s identity checks. Builds in C++11 like a sketch.
#include "doctest_el.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include <deque>

#include "encoderless/imu/mpu6050.h"
#include "fakes/fake_i2c_bus.h"

using encoderless::Mpu6050;
using encoderless::Status;
using encoderless::fakes::FakeI2cBus;
using encoderless::fakes::I2cDeviceModel;

namespace {

// Registers that keep what is written (auto-increment), WHO_AM_I, and a FIFO the test fills.
class FakeMpu : public I2cDeviceModel {
 public:
  FakeMpu() {
    memset(regs, 0, sizeof(regs));
    regs[0x6B] = 0x40;
    regs[0x75] = 0x68;
  }
  void selectRegister(uint8_t reg) override { ptr = reg; }
  void writeByte(uint8_t v) override {
    if (ptr == 0x6A && (v & 0x04)) fifo.clear();
    regs[ptr] = ptr == 0x6A ? uint8_t(v & 0xF0) : v;
    ptr = uint8_t(ptr + 1);
  }
  uint8_t readByte() override {
    uint8_t v;
    if (ptr == 0x72) {
      v = uint8_t(fifo.size() >> 8);
    } else if (ptr == 0x73) {
      v = uint8_t(fifo.size());
    } else if (ptr == 0x74) {
      v = fifo.empty() ? 0 : fifo.front();
      if (!fifo.empty()) fifo.pop_front();
      return v;  // streaming port: the pointer stays
    } else if (ptr == 0x3A) {
      v = regs[0x3A];
      regs[0x3A] = 0;
    } else {
      v = regs[ptr];
    }
    ptr = uint8_t(ptr + 1);
    return v;
  }
  void pushSample(int16_t raw) {
    fifo.push_back(uint8_t(uint16_t(raw) >> 8));
    fifo.push_back(uint8_t(raw));
  }
  uint8_t regs[128];
  uint8_t ptr = 0;
  std::deque<uint8_t> fifo;
};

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

TEST_CASE("begin identity checks") {
  FakeI2cBus bus;
  FakeMpu dev;
  bus.attach(0x68, &dev);
  Mpu6050<FakeI2cBus> imu(bus);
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

TEST_CASE("INT_STATUS overflow bit: read once the count nears 512 (MPU6500-class FIFO), not before") {
  FakeI2cBus bus;
  FakeMpu dev;
  bus.attach(0x68, &dev);
  Mpu6050<FakeI2cBus> imu(bus);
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

TEST_CASE("a stale INT_STATUS overflow bit from before begin() is cleared while settling") {
  FakeI2cBus bus;
  FakeMpu dev;
  bus.attach(0x68, &dev);
  Mpu6050<FakeI2cBus> imu(bus);
  dev.regs[0x3A] = 0x10;
  REQUIRE(imu.begin(0) == Status::Ok);
  CHECK(imu.update(60000) == Status::NoData);
  CHECK(dev.regs[0x3A] == 0);
  for (int i = 0; i < 300; ++i) dev.pushSample(131);
  CHECK(imu.update(70000) == Status::Ok);
  CHECK(imu.counters().fifoResets == 0);
}

TEST_CASE("the configuration check takes a call that finds the FIFO empty, not one that reads samples") {
  FakeI2cBus bus;
  FakeMpu dev;
  bus.attach(0x68, &dev);
  Mpu6050<FakeI2cBus> imu(bus);
  REQUIRE(imu.begin(0) == Status::Ok);
  CHECK(imu.update(10000) == Status::Busy);
  CHECK(imu.update(60000) == Status::NoData);  // running: the first check is due 1 s from here
  uint32_t t = 60000 + 1000000 + 1000;
  auto transfersOf = [&](uint32_t at, Status want) {
    const uint32_t n0 = bus.transfers();
    CHECK(imu.update(at) == want);
    return bus.transfers() - n0;
  };
  dev.pushSample(131);
  CHECK(transfersOf(t, Status::Ok) == 2);          // check due, but a sample: count and data only
  CHECK(transfersOf(t + 100, Status::NoData) == 3);  // empty: count, then the two check reads
  CHECK(transfersOf(t + 200, Status::NoData) == 1);  // checked: the next is 1 s away
  // A loop that never finds the FIFO empty checks before its read once the no-data limit overdue.
  t += 1000000;
  int checks = 0;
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

TEST_CASE("a sample found at the first look after the wait still starts a wait for the next") {
  // The next sample cannot come before a period after the earliest this one could: no count polls
  // for the rest of that period (before, a read with no empty look before it left no wait at all).
  FakeI2cBus bus;
  FakeMpu dev;
  bus.attach(0x68, &dev);
  Mpu6050<FakeI2cBus> imu(bus);
  REQUIRE(imu.begin(0) == Status::Ok);
  CHECK(imu.update(10000) == Status::Busy);
  CHECK(imu.update(60000) == Status::NoData);  // running, FIFO empty
  auto transfersOf = [&](uint32_t at) {
    const uint32_t n0 = bus.transfers();
    imu.update(at);
    return bus.transfers() - n0;
  };
  dev.pushSample(131);
  CHECK(transfersOf(61000) == 2);  // the sample; the next comes no sooner than 60000 + 4688
  dev.pushSample(131);
  CHECK(transfersOf(66000) == 2);  // found at the first look: the next no sooner than 64688 + 4688
  for (uint32_t t = 67000; t <= 69000; t += 1000) CHECK(transfersOf(t) == 0);
  CHECK(transfersOf(70000) == 1);  // the wait is over: a count read (empty)
  CHECK(imu.counters().samples == 2);
}
