// Unchanged sketches run by the native runtime on a BareBoard: the HelloEncoderless example, a
// plain Wire/Servo/EEPROM sketch and a sketch that uses the library's Arduino adapters. Each
// sketch is compiled into its own namespace (its includes are already done above, so they are
// no-ops there), so several sketches live in one test program.
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>

#include <string>

#include "arduino_sim.h"
#include "models_off.h"
#include "bare_board.h"
#include "fakes/fake_i2c_bus.h"
// Everything the sketches include, at global scope, before the sketches.
#include <Arduino.h>
#include <EEPROM.h>
#include <Encoderless.h>
#include <Servo.h>
#include <Wire.h>

namespace hello {
#include "../../../../examples/HelloEncoderless/HelloEncoderless.ino"
}
namespace wse {
#include "sketches/WireServoEeprom/WireServoEeprom.ino"
}
namespace adapters {
#include "sketches/LibraryAdapters/LibraryAdapters.ino"
}

using arduino_sim::BareBoard;

namespace {
struct Mpu : encoderless::fakes::I2cDeviceModel {
  uint8_t r[256] = {};
  uint8_t ptr = 0, fifo = 0;
  Mpu() { r[0x75] = 0x68; }
  void selectRegister(uint8_t reg) override { ptr = reg; }
  void writeByte(uint8_t v) override { r[ptr++] = v; }
  uint8_t readByte() override { return ptr == 0x74 ? fifo++ : r[ptr++]; }
};

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
}  // namespace


TEST_CASE("HelloEncoderless prints the library version once a second") {
  BareBoard b;
  arduino_sim::RunOptions o;
  o.seconds = 3.5;
  const arduino_sim::RunResult r = arduino_sim::run(b, hello::setup, hello::loop, o);
  CHECK(r.timeLimit);
  const std::string line = std::string("Encoderless ") + ENCODERLESS_VERSION_STRING + "\r\n";
  CHECK(count(b.serialOutput(), line) == 4u);  // at 0, 1, 2 and 3 s
  CHECK(b.serialOutput().size() == 4 * line.size());
  CHECK(r.loops == 3u);
}

TEST_CASE("a Wire/Servo/EEPROM sketch: register read, boot counter kept across runs, timed servo frames") {
  ModelsOff off;
  BareBoard b;
  Mpu mpu;
  b.i2c().attach(0x68, &mpu);
  arduino_sim::RunOptions o;
  o.seconds = 2.05;
  arduino_sim::RunResult r = arduino_sim::run(b, wse::setup, wse::loop, o);
  CHECK(r.timeLimit);
  const std::string out = b.serialOutput();
  CHECK(out.find("WHO_AM_I err=0 n=1 value=0x68\r\n") != std::string::npos);
  CHECK(out.find("boot 1\r\n") != std::string::npos);
  CHECK(out.find("t=1000\r\nt=2000\r\n") != std::string::npos);
  CHECK(b.eeprom()[0] == 1);
  // The servo: 1500 µs at attach (the Servo default), 1300 µs written at once, then one 10 µs
  // step per 20 ms frame.
  const auto& log = b.servoLog();
  REQUIRE(log.size() > 100u);
  CHECK(log[0].pin == 7);
  CHECK(log[0].pulseUs == 1500);
  CHECK(log[1].pulseUs == 1300);
  CHECK(log[1].timeUs == log[0].timeUs);
  for (size_t i = 2; i < log.size(); ++i) {
    const uint64_t dt = log[i].timeUs - log[i - 1].timeUs;
    CHECK(dt >= 19990u);
    CHECK(dt <= 20010u);
    const int d = int(log[i].pulseUs) - int(log[i - 1].pulseUs);
    CHECK((d == 10 || d == -10));
    CHECK(log[i].pulseUs >= 1290);
    CHECK(log[i].pulseUs <= 1710);
  }
  CHECK(log.size() == 2u + 2040u / 20u);  // a write per frame after setup, for 2.05 s
  // Power cycle: the same board (same EEPROM), the sketch starts again.
  b.clearSerialOutput();
  r = arduino_sim::run(b, wse::setup, wse::loop, o);
  CHECK(b.serialOutput().find("boot 2\r\n") != std::string::npos);
}

TEST_CASE("the library's adapters on the native runtime: WireBus, ServoPin, AnalogPin, EepromStorage") {
  ModelsOff off;
  BareBoard b;
  Mpu mpu;
  b.i2c().attach(0x68, &mpu);
  b.setAnalog(0, 512);
  arduino_sim::RunOptions o;
  o.seconds = 1.5;
  const arduino_sim::RunResult r = arduino_sim::run(b, adapters::setup, adapters::loop, o);
  CHECK(r.timeLimit);
  const std::string out = b.serialOutput();
  CHECK(out.find("who ok 68\r\n") != std::string::npos);
  CHECK(out.find("burst ok 0 63\r\n") != std::string::npos);  // 64 bytes in two 32-byte chunks
  CHECK(out.find("ir 2.500\r\n") != std::string::npos);
  CHECK(out.find("eeprom ok\r\n") != std::string::npos);
  CHECK(out.find("stopped\r\n") != std::string::npos);
  CHECK(b.eeprom()[100] == 0x5A);
  // one WHO_AM_I read and two burst chunks, each a single FakeI2cBus read
  CHECK(b.i2c().transfers() == 3u);
  const auto& log = b.servoLog();
  REQUIRE(log.size() == 3u);  // attach (1500 µs default), the write, the stop
  CHECK(log[0].pin == 6);
  CHECK(log[0].pulseUs == 1500);
  CHECK(log[1].pulseUs == 1600);
  CHECK(log[2].pulseUs == 0);  // stopped: no pulses
  CHECK(log[2].timeUs - log[1].timeUs >= 1000000u);
  CHECK(log[2].timeUs - log[1].timeUs < 1000100u);
}

TEST_CASE("WireBus on a stuck bus reports BusTimeout after its 5 ms timeout instead of hanging") {
  BareBoard b;
  Mpu mpu;
  b.i2c().attach(0x68, &mpu);
  b.i2c().setStuck(true);
  arduino_sim::RunOptions o;
  o.seconds = 0.5;
  const arduino_sim::RunResult r = arduino_sim::run(b, adapters::setup, adapters::loop, o);
  CHECK_FALSE(r.halted);
  CHECK(b.serialOutput().find("who bus timeout 0\r\n") != std::string::npos);
  CHECK(b.serialOutput().find("burst bus timeout") != std::string::npos);
}
