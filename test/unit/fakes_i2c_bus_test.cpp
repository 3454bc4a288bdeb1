// Status has an ADL toString() returning const char*: make doctest use its own.
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>
#include <stdint.h>

#include "fakes/fake_i2c_bus.h"

using encoderless::Status;
using encoderless::fakes::FakeI2cBus;
using encoderless::fakes::I2cDeviceModel;

namespace {
// 256 auto-incrementing registers; register 0x74 is a streaming port (pointer does not move).
struct RegFile : I2cDeviceModel {
  uint8_t regs[256] = {};
  uint8_t ptr = 0;
  int selects = 0;
  void selectRegister(uint8_t r) override {
    ptr = r;
    ++selects;
  }
  void writeByte(uint8_t v) override {
    regs[ptr] = v;
    if (ptr != 0x74) ++ptr;
  }
  uint8_t readByte() override { return ptr == 0x74 ? regs[0x74]++ : regs[ptr++]; }
};
}  // namespace

TEST_CASE("devices by address: read, write, absent address NACKs") {
  FakeI2cBus bus;
  RegFile a, b;
  bus.attach(0x68, &a);
  bus.attach(0x69, &b);
  a.regs[0x75] = 0x68;
  uint8_t v = 0;
  CHECK(bus.read(0x68, 0x75, &v, 1) == Status::Ok);
  CHECK(v == 0x68);
  const uint8_t w[] = {1, 2, 3};
  CHECK(bus.write(0x69, 0x10, w, 3) == Status::Ok);
  CHECK(b.regs[0x10] == 1);
  CHECK(b.regs[0x12] == 3);
  CHECK(a.regs[0x10] == 0);
  CHECK(bus.read(0x50, 0x00, &v, 1) == Status::BusNack);
  CHECK(bus.probe(0x50) == Status::BusNack);
  CHECK(bus.probe(0x68) == Status::Ok);
  CHECK(bus.device(0x69) == &b);
  CHECK(bus.device(0x50) == nullptr);
  bus.detach(0x69);
  CHECK(bus.write(0x69, 0x10, w, 1) == Status::BusNack);
  CHECK(bus.transfers() == 6);
  CHECK(bus.bytesWritten() == 4);
  CHECK(bus.bytesRead() == 2);
  CHECK(bus.failedTransfers() == 3);
}

TEST_CASE("readCurrent continues from the device's pointer") {
  FakeI2cBus bus;
  RegFile a;
  bus.attach(0x68, &a);
  for (int i = 0; i < 8; ++i) a.regs[i] = uint8_t(10 + i);
  uint8_t buf[4];
  CHECK(bus.read(0x68, 0x00, buf, 2) == Status::Ok);
  CHECK(bus.readCurrent(0x68, buf, 2) == Status::Ok);
  CHECK(buf[0] == 12);
  CHECK(buf[1] == 13);
  CHECK(a.selects == 1);
}

TEST_CASE("global fault injection: next n, always, clear") {
  FakeI2cBus bus;
  RegFile a;
  bus.attach(0x68, &a);
  uint8_t v = 0;
  bus.failNext(2, Status::BusTimeout);
  CHECK(bus.read(0x68, 0, &v, 1) == Status::BusTimeout);
  CHECK(bus.write(0x68, 0, &v, 1) == Status::BusTimeout);
  CHECK(a.selects == 0);  // faults do not reach the device
  CHECK(bus.read(0x68, 0, &v, 1) == Status::Ok);
  bus.failAlways(Status::BusError);
  for (int i = 0; i < 5; ++i) CHECK(bus.read(0x68, 0, &v, 1) == Status::BusError);
  bus.clearFaults();
  CHECK(bus.read(0x68, 0, &v, 1) == Status::Ok);
}

TEST_CASE("per-address faults hit only their address") {
  FakeI2cBus bus;
  RegFile a, b;
  bus.attach(0x68, &a);
  bus.attach(0x1E, &b);
  uint8_t v = 0;
  bus.failNextAt(0x68, 1, Status::BusNack);
  CHECK(bus.read(0x1E, 0, &v, 1) == Status::Ok);
  CHECK(bus.read(0x68, 0, &v, 1) == Status::BusNack);
  CHECK(bus.read(0x68, 0, &v, 1) == Status::Ok);
  bus.failAlwaysAt(0x1E, Status::BusTimeout);
  for (int i = 0; i < 3; ++i) {
    CHECK(bus.read(0x1E, 0, &v, 1) == Status::BusTimeout);
    CHECK(bus.read(0x68, 0, &v, 1) == Status::Ok);
  }
  bus.failNextAt(0x1E, 1, Status::BusNack);  // replaces the "always" entry of that address
  CHECK(bus.read(0x1E, 0, &v, 1) == Status::BusNack);
  CHECK(bus.read(0x1E, 0, &v, 1) == Status::Ok);
  // More addresses than slots: the oldest entries are replaced, nothing overflows.
  for (uint8_t addr = 0x20; addr < 0x30; ++addr) bus.failAlwaysAt(addr, Status::BusError);
  CHECK(bus.probe(0x2F) == Status::BusError);
  bus.clearFaults();
  CHECK(bus.probe(0x2F) == Status::BusNack);  // just absent
}

TEST_CASE("a stuck bus times out everything until released") {
  FakeI2cBus bus;
  RegFile a;
  bus.attach(0x68, &a);
  uint8_t v = 0;
  bus.setStuck(true);
  CHECK(bus.stuck());
  CHECK(bus.read(0x68, 0, &v, 1) == Status::BusTimeout);
  CHECK(bus.write(0x68, 0, &v, 1) == Status::BusTimeout);
  CHECK(bus.probe(0x68) == Status::BusTimeout);
  CHECK(a.selects == 0);
  bus.setStuck(false);
  CHECK(bus.read(0x68, 0, &v, 1) == Status::Ok);
}

TEST_CASE("the transfer log keeps the last 32 transfers in order") {
  FakeI2cBus bus;
  RegFile a;
  bus.attach(0x68, &a);
  a.regs[5] = 0xAB;
  uint8_t v = 0x42;
  CHECK(bus.logSize() == 0);
  bus.write(0x68, 0x6B, &v, 1);
  bus.read(0x68, 5, &v, 1);
  bus.probe(0x11);
  REQUIRE(bus.logSize() == 3);
  CHECK(bus.logAt(0).kind == FakeI2cBus::Transfer::Write);
  CHECK(bus.logAt(0).reg == 0x6B);
  CHECK(bus.logAt(0).first == 0x42);
  CHECK(bus.logAt(1).kind == FakeI2cBus::Transfer::Read);
  CHECK(bus.logAt(1).first == 0xAB);
  CHECK(bus.logAt(2).kind == FakeI2cBus::Transfer::Probe);
  CHECK(bus.logAt(2).status == Status::BusNack);
  for (int i = 0; i < 40; ++i) bus.read(0x68, uint8_t(i), &v, 1);
  CHECK(int(bus.logSize()) == int(FakeI2cBus::kLogSize));
  CHECK(bus.logAt(0).reg == 40 - 32);
  CHECK(bus.lastTransfer().reg == 39);
  bus.clearLog();
  CHECK(bus.logSize() == 0);
}

TEST_CASE("a streaming port is read through one selection") {
  FakeI2cBus bus;
  RegFile a;
  bus.attach(0x68, &a);
  uint8_t buf[100];
  CHECK(bus.read(0x68, 0x74, buf, 100) == Status::Ok);
  for (int i = 0; i < 100; ++i) CHECK(buf[i] == uint8_t(i));
}
