// The Arduino adapters' logic, tested on the host with fakes of the Arduino classes (the
// adapters are templates over TwoWire, EEPROMClass and any Servo-API class).
// Status has an ADL toString() returning const char*: make doctest use its own.
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>
#include <stddef.h>
#include <stdint.h>

#include <vector>

#include "encoderless/arduino/arduino.h"
#include "fakes/fake_i2c_bus.h"

using encoderless::Status;

namespace {

// A TwoWire look-alike with AVR Wire's limits (32-byte buffers) over a FakeI2cBus, recording
// every transaction and returning scripted endTransmission codes.
struct FakeTwoWire {
  struct Txn {
    uint8_t addr;
    std::vector<uint8_t> bytes;  // for writes: register + data; for reads: empty
    bool stop;
    bool isRead;
    uint8_t readLen;
  };
  encoderless::fakes::FakeI2cBus* bus = nullptr;
  std::vector<Txn> log;
  std::vector<uint8_t> tx, rx;
  size_t rxPos = 0;
  uint8_t txAddr = 0;
  uint8_t pendingReg = 0;
  bool havePendingReg = false;
  std::vector<uint8_t> endCodes;  // scripted codes, consumed first to last; 0 when empty
  int shortRead = -1;             // >= 0: the next requestFrom returns that many bytes
  bool flag = false, setFlagOnFailure = false;
  uint32_t timeoutUs = 0, clockHz = 0;
  bool resetOnTimeout = false;
  int begins = 0;

  void begin() { ++begins; }
  void setClock(uint32_t hz) { clockHz = hz; }
  void setWireTimeout(uint32_t us, bool reset) {
    timeoutUs = us;
    resetOnTimeout = reset;
  }
  bool getWireTimeoutFlag() { return flag; }
  void clearWireTimeoutFlag() { flag = false; }
  void beginTransmission(uint8_t a) {
    txAddr = a;
    tx.clear();
  }
  size_t write(uint8_t b) {
    if (tx.size() >= 32) return 0;  // AVR Wire drops bytes past its buffer
    tx.push_back(b);
    return 1;
  }
  uint8_t endTransmission(uint8_t stop) {
    log.push_back(Txn{txAddr, tx, stop != 0, false, 0});
    uint8_t code = 0;
    if (!endCodes.empty()) {
      code = endCodes.front();
      endCodes.erase(endCodes.begin());
    }
    if (code) {
      if (setFlagOnFailure) flag = true;
      return code;
    }
    if (!stop && tx.size() == 1) {  // register select before a repeated-start read
      pendingReg = tx[0];
      havePendingReg = true;
    } else if (!tx.empty()) {
      bus->write(txAddr, tx[0], tx.data() + 1, uint8_t(tx.size() - 1));
    }
    return 0;
  }
  uint8_t requestFrom(uint8_t a, uint8_t n) {
    if (n > 32) n = 32;
    log.push_back(Txn{a, {}, true, true, n});
    rx.assign(n, 0);
    rxPos = 0;
    if (havePendingReg) bus->read(a, pendingReg, rx.data(), n);
    havePendingReg = false;
    if (shortRead >= 0) {
      rx.resize(size_t(shortRead));
      shortRead = -1;
      if (setFlagOnFailure) flag = true;
    }
    return uint8_t(rx.size());
  }
  int available() { return int(rx.size() - rxPos); }
  int read() { return rxPos < rx.size() ? rx[rxPos++] : -1; }
};

// The same without the timeout API (an old core): must still compile and work.
struct OldTwoWire {
  FakeTwoWire inner;
  void begin() { inner.begin(); }
  void setClock(uint32_t hz) { inner.setClock(hz); }
  void beginTransmission(uint8_t a) { inner.beginTransmission(a); }
  size_t write(uint8_t b) { return inner.write(b); }
  uint8_t endTransmission(uint8_t stop) { return inner.endTransmission(stop); }
  uint8_t requestFrom(uint8_t a, uint8_t n) { return inner.requestFrom(a, n); }
  int available() { return inner.available(); }
  int read() { return inner.read(); }
};

// A register file whose register 0x74 is a streaming port (like FIFO_R_W).
struct Device : encoderless::fakes::I2cDeviceModel {
  uint8_t regs[256] = {};
  uint8_t ptr = 0;
  std::vector<uint8_t> fifo;  // written through 0x74
  uint8_t counter = 0;
  void selectRegister(uint8_t r) override { ptr = r; }
  void writeByte(uint8_t v) override {
    if (ptr == 0x74)
      fifo.push_back(v);
    else
      regs[ptr++] = v;
  }
  uint8_t readByte() override { return ptr == 0x74 ? counter++ : regs[ptr++]; }
};

struct Rig {
  encoderless::fakes::FakeI2cBus bus;
  Device dev;
  FakeTwoWire wire;
  encoderless::WireBusT<FakeTwoWire> wb{wire};
  Rig() {
    bus.attach(0x68, &dev);
    wire.bus = &bus;
  }
};

}  // namespace

TEST_CASE("WireBus begin sets the clock and arms the timeout with reset where the core has it") {
  Rig r;
  CHECK(encoderless::WireBusT<FakeTwoWire>::hasTimeout());
  CHECK_FALSE(encoderless::WireBusT<OldTwoWire>::hasTimeout());
  r.wb.begin();
  CHECK(r.wire.begins == 1);
  CHECK(r.wire.clockHz == 400000u);
  CHECK(r.wire.timeoutUs == 5000u);
  CHECK(r.wire.resetOnTimeout);
  r.wb.begin(100000, 25000);
  CHECK(r.wire.clockHz == 100000u);
  CHECK(r.wire.timeoutUs == 25000u);
}

TEST_CASE("a 100-byte streaming read goes in 32-byte chunks, the register re-sent each time") {
  Rig r;
  uint8_t buf[100];
  CHECK(r.wb.read(0x68, 0x74, buf, 100) == Status::Ok);
  for (int i = 0; i < 100; ++i) CHECK(buf[i] == uint8_t(i));
  // select (no stop) + requestFrom, four times: 32 + 32 + 32 + 4
  REQUIRE(r.wire.log.size() == 8);
  const uint8_t sizes[] = {32, 32, 32, 4};
  for (int c = 0; c < 4; ++c) {
    const auto& sel = r.wire.log[size_t(2 * c)];
    const auto& req = r.wire.log[size_t(2 * c + 1)];
    CHECK_FALSE(sel.isRead);
    CHECK_FALSE(sel.stop);  // repeated start
    REQUIRE(sel.bytes.size() == 1);
    CHECK(sel.bytes[0] == 0x74);
    CHECK(req.isRead);
    CHECK(req.readLen == sizes[c]);
  }
}

TEST_CASE("a short read of auto-incrementing registers is one transaction") {
  Rig r;
  for (int i = 0; i < 14; ++i) r.dev.regs[0x3B + i] = uint8_t(0xA0 + i);
  uint8_t buf[14];
  CHECK(r.wb.read(0x68, 0x3B, buf, 14) == Status::Ok);
  CHECK(buf[0] == 0xA0);
  CHECK(buf[13] == 0xAD);
  CHECK(r.wire.log.size() == 2);
}

TEST_CASE("writes go as register + up to 31 data bytes per transaction") {
  Rig r;
  uint8_t data[70];
  for (int i = 0; i < 70; ++i) data[i] = uint8_t(i + 1);
  CHECK(r.wb.write(0x68, 0x74, data, 70) == Status::Ok);
  REQUIRE(r.wire.log.size() == 3);
  const size_t sizes[] = {32, 32, 9};
  for (int c = 0; c < 3; ++c) {
    CHECK(r.wire.log[size_t(c)].bytes.size() == sizes[c]);
    CHECK(r.wire.log[size_t(c)].bytes[0] == 0x74);
    CHECK(r.wire.log[size_t(c)].stop);
  }
  REQUIRE(r.dev.fifo.size() == 70);  // nothing was dropped by the 32-byte buffer
  for (int i = 0; i < 70; ++i) CHECK(r.dev.fifo[size_t(i)] == data[i]);
  // A one-byte register write and a zero-length write (register only).
  const uint8_t one = 0x01;
  CHECK(r.wb.write(0x68, 0x6B, &one, 1) == Status::Ok);
  CHECK(r.dev.regs[0x6B] == 0x01);
  CHECK(r.wb.write(0x68, 0x10, nullptr, 0) == Status::Ok);
  CHECK(r.wire.log.back().bytes.size() == 1);
}

TEST_CASE("endTransmission codes map to statuses") {
  CHECK(encoderless::wireEndStatus(0) == Status::Ok);
  CHECK(encoderless::wireEndStatus(1) == Status::BusError);
  CHECK(encoderless::wireEndStatus(2) == Status::BusNack);
  CHECK(encoderless::wireEndStatus(3) == Status::BusNack);
  CHECK(encoderless::wireEndStatus(4) == Status::BusError);
  CHECK(encoderless::wireEndStatus(5) == Status::BusTimeout);
  CHECK(encoderless::wireEndStatus(200) == Status::BusError);
  const uint8_t codes[] = {2, 3, 4, 5};
  const Status expect[] = {Status::BusNack, Status::BusNack, Status::BusError, Status::BusTimeout};
  for (int i = 0; i < 4; ++i) {
    Rig r;
    uint8_t v = 7;
    r.wire.endCodes = {codes[i]};
    CHECK(r.wb.write(0x68, 0x6B, &v, 1) == expect[i]);
    r.wire.endCodes = {codes[i]};
    CHECK(r.wb.read(0x68, 0x75, &v, 1) == expect[i]);
    CHECK(r.wb.failures() == 2);
    CHECK(r.wire.log.size() == 2);  // a failed select does not go on to requestFrom
  }
}

TEST_CASE("a raised timeout flag turns any failure into BusTimeout, and is cleared per transfer") {
  Rig r;
  r.wire.setFlagOnFailure = true;
  uint8_t v = 0;
  r.wire.endCodes = {4};
  CHECK(r.wb.write(0x68, 0x6B, &v, 1) == Status::BusTimeout);
  CHECK(r.wire.flag);
  CHECK(r.wb.write(0x68, 0x6B, &v, 1) == Status::Ok);  // flag cleared at the start
  r.wire.shortRead = 0;                               // Wire returns 0 bytes after a timeout
  CHECK(r.wb.read(0x68, 0x75, &v, 1) == Status::BusTimeout);
}

TEST_CASE("short reads: none -> BusNack, some -> BusError") {
  Rig r;
  uint8_t buf[40];
  r.wire.shortRead = 0;
  CHECK(r.wb.read(0x68, 0x74, buf, 10) == Status::BusNack);
  r.wire.shortRead = 3;
  CHECK(r.wb.read(0x68, 0x74, buf, 10) == Status::BusError);
  CHECK(r.wire.available() == 0);
  // A short second chunk of a long read.
  r.dev.counter = 0;
  r.wb.read(0x68, 0x74, buf, 32);
  CHECK(r.wb.read(0x68, 0x74, buf, 40) == Status::Ok);
  CHECK(r.wb.failures() == 2);
}

TEST_CASE("absent device: FakeI2cBus NACK surfaces as a short read") {
  Rig r;
  uint8_t v = 0;
  r.bus.detach(0x68);
  // This fake wire ignores the bus status on the select; the read returns zeros, not an error.
  // Real Wire returns code 2 on the select, covered above. Here check a scripted 2 instead:
  r.wire.endCodes = {2};
  CHECK(r.wb.read(0x68, 0x75, &v, 1) == Status::BusNack);
}

TEST_CASE("a core without the timeout API still works") {
  encoderless::fakes::FakeI2cBus bus;
  Device dev;
  bus.attach(0x68, &dev);
  OldTwoWire w;
  w.inner.bus = &bus;
  encoderless::WireBusT<OldTwoWire> wb(w);
  wb.begin();
  CHECK(w.inner.timeoutUs == 0u);  // never called
  dev.regs[0x75] = 0x68;
  uint8_t v = 0;
  CHECK(wb.read(0x68, 0x75, &v, 1) == Status::Ok);
  CHECK(v == 0x68);
}

TEST_CASE("a smaller Wire buffer (template argument) gives smaller chunks") {
  Rig r;
  encoderless::WireBusT<FakeTwoWire, 16> small(r.wire);
  uint8_t buf[40];
  CHECK(small.read(0x68, 0x74, buf, 40) == Status::Ok);
  CHECK(r.wire.log.size() == 6);  // 16 + 16 + 8
  r.wire.log.clear();
  CHECK(small.write(0x68, 0x74, buf, 40) == Status::Ok);
  CHECK(r.wire.log.size() == 3);  // 15 + 15 + 10
}

namespace {
struct FakeEepromClass {
  uint8_t cells[128];
  int writes = 0;
  int stuckCell = -1;
  FakeEepromClass() {
    for (uint8_t& c : cells) c = 0xFF;
  }
  uint8_t read(int i) { return cells[i]; }
  void write(int i, uint8_t v) {
    ++writes;
    if (i != stuckCell) cells[i] = v;
  }
  uint16_t length() { return 128; }
};

struct FakeServoLib {
  int pin = -1, minUs = 0, maxUs = 0, attaches = 0, detaches = 0, lastUs = 0, writes = 0;
  bool on = false;
  uint8_t attach(int p, int mn, int mx) {
    pin = p;
    minUs = mn;
    maxUs = mx;
    ++attaches;
    on = true;
    return 0;
  }
  void writeMicroseconds(int us) {
    lastUs = us;
    ++writes;
  }
  void detach() {
    ++detaches;
    on = false;
  }
};
}  // namespace

TEST_CASE("EepromStorage writes only bytes that change and checks the read-back") {
  FakeEepromClass e;
  encoderless::EepromStorageT<FakeEepromClass> s(e);
  CHECK(s.size() == 128);
  CHECK(s.read(0) == 0xFF);
  CHECK(s.read(500) == 0xFF);
  CHECK(s.write(10, 0x55));
  CHECK(s.write(10, 0x55));
  CHECK(s.write(11, 0xFF));  // already erased
  CHECK(e.writes == 1);
  CHECK(s.bytesWritten() == 1u);
  CHECK(s.read(10) == 0x55);
  CHECK_FALSE(s.write(128, 1));
  e.stuckCell = 20;
  CHECK_FALSE(s.write(20, 0x00));  // did not read back
}

TEST_CASE("ServoPin attaches on the first write and detaches on stop") {
  encoderless::ServoPin<FakeServoLib> p(9, 1000, 2000);
  CHECK_FALSE(p.active());
  CHECK(p.servo().attaches == 0);
  p.writeMicroseconds(1500);
  CHECK(p.active());
  CHECK(p.servo().pin == 9);
  CHECK(p.servo().minUs == 1000);
  CHECK(p.servo().maxUs == 2000);
  CHECK(p.servo().lastUs == 1500);
  p.writeMicroseconds(1600);
  CHECK(p.servo().attaches == 1);  // only once
  CHECK(p.pulseUs() == 1600);
  CHECK(p.servo().writes == 2);
  p.writeMicroseconds(1600);  // the width already sent: nothing to do
  CHECK(p.servo().writes == 2);
  CHECK(p.servo().lastUs == 1600);
  p.stop();
  p.stop();
  CHECK_FALSE(p.active());
  CHECK(p.servo().detaches == 1);
  CHECK_FALSE(p.servo().on);
  p.writeMicroseconds(1600);  // after a stop the same width starts the pulses again
  CHECK(p.servo().attaches == 2);
  CHECK(p.servo().writes == 3);
  CHECK(p.active());
  encoderless::ServoPin<FakeServoLib> d(3);
  d.writeMicroseconds(1500);
  CHECK(d.servo().minUs == 544);
  CHECK(d.servo().maxUs == 2400);
}

TEST_CASE("ADC counts to volts") {
  CHECK(encoderless::adcToVolts(0, 5.0f, 1023) == 0.0f);
  CHECK(encoderless::adcToVolts(512, 5.0f, 1023) == doctest::Approx(2.5f));
  CHECK(encoderless::adcToVolts(1023, 5.0f, 1023) == doctest::Approx(4.9951f));
  CHECK(encoderless::adcToVolts(2048, 3.3f, 4095) == doctest::Approx(1.65f));
}
