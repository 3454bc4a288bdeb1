// The native Arduino runtime's API on a BareBoard: simulated time and its cost model, Serial
// formats and timing, pins, analog, random, EEPROM, Servo, Wire over FakeI2cBus, and the runner.
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "arduino_sim.h"
#include "models_off.h"
#include "bare_board.h"
#include "fakes/fake_i2c_bus.h"
// The Arduino headers last: their AVR-style macros (min, max, abs...) stay defined from here on.
#include <Arduino.h>
#include <EEPROM.h>
#include <Servo.h>
#include <Wire.h>

using arduino_sim::BareBoard;
using encoderless::Status;

namespace {

// Registers 0..255 with auto-increment; 0x74 streams a counter (a FIFO_R_W stand-in).
struct Regs : encoderless::fakes::I2cDeviceModel {
  uint8_t r[256] = {};
  uint8_t ptr = 0, counter = 0;
  Regs() { r[0x75] = 0x68; }
  void selectRegister(uint8_t reg) override { ptr = reg; }
  void writeByte(uint8_t v) override {
    if (ptr != 0x74) r[ptr++] = v;
  }
  uint8_t readByte() override { return ptr == 0x74 ? counter++ : r[ptr++]; }
};


std::string printed(BareBoard& b) {
  std::string s = b.serialOutput();
  b.clearSerialOutput();
  return s;
}

}  // namespace

TEST_CASE("micros and millis cost 4 us per call, micros has 4 us steps, delay takes its time") {
  ModelsOff off;  // the calls' own costs (the poll and IR work: compute_model_test.cpp)
  BareBoard b;
  arduino_sim::begin(b);
  b.advanceTo(1001);
  const unsigned long t0 = micros();
  const unsigned long t1 = micros();
  CHECK(t0 == 1000u);  // 1001 rounded down to the 4 µs tick
  CHECK(t1 - t0 == 4u);
  CHECK(b.nowUs() == 1009u);
  delay(1500);
  CHECK(b.nowUs() == 1501009u);
  CHECK(millis() == 1501u);
  delayMicroseconds(10);
  CHECK(b.nowUs() == 1501023u);
  arduino_sim::end();
}

TEST_CASE("a busy loop on micros() ends, 4 us per poll") {
  ModelsOff off;  // the calls' own costs (the poll and IR work: compute_model_test.cpp)
  BareBoard b;
  arduino_sim::begin(b);
  const unsigned long start = micros();
  int polls = 0;
  while (micros() - start < 1000UL) ++polls;
  CHECK(polls == 249);  // reads at 4, 8, ... 996 µs are < 1000
  CHECK(b.nowUs() == 1004u);
  arduino_sim::end();
}

TEST_CASE("micros wraps like the AVR one when offset, and millis keeps counting") {
  ModelsOff off;  // the calls' own costs (the poll and IR work: compute_model_test.cpp)
  BareBoard b;
  arduino_sim::begin(b);
  arduino_sim::setMicrosOffset(0xFFFFFFFFu - 999u);
  const unsigned long before = micros();
  delay(2);
  const unsigned long after = micros();
  CHECK(before > 0xFFFFF000u);
  CHECK(after < 2000u);
  CHECK(uint32_t(after - before) == 2004u);
  CHECK(millis() == 4294968u);  // (2^32 - 1000 + 2008 µs) / 1000, not wrapped
  arduino_sim::setMicrosOffset(0);
  arduino_sim::end();
}

TEST_CASE("Print formats numbers like the AVR core") {
  BareBoard b;
  arduino_sim::begin(b);
  Serial.print(42);
  Serial.print(' ');
  Serial.print(-42);
  Serial.print(' ');
  Serial.print(255, HEX);
  Serial.print(' ');
  Serial.print(-1, HEX);  // 32-bit two's complement, as a long on AVR
  Serial.print(' ');
  Serial.print(5, BIN);
  Serial.print(' ');
  Serial.print(8, OCT);
  Serial.print(' ');
  Serial.print((unsigned char)65);
  Serial.print(' ');
  Serial.print('A');
  Serial.print(' ');
  Serial.print(4000000000UL);
  CHECK(printed(b) == "42 -42 FF FFFFFFFF 101 10 65 A 4000000000");
  Serial.print(3.14159);
  Serial.print(' ');
  Serial.print(2.5, 0);
  Serial.print(' ');
  Serial.print(-0.5, 0);
  Serial.print(' ');
  Serial.print(1.23456, 4);
  Serial.print(' ');
  Serial.print(16777217.0);  // float arithmetic: 2^24 + 1 is not a float
  Serial.print(' ');
  Serial.print(NAN);
  Serial.print(' ');
  Serial.print(INFINITY);
  Serial.print(' ');
  Serial.print(5e9);
  Serial.print(' ');
  Serial.print(-0.001, 2);
  CHECK(printed(b) == "3.14 3 -1 1.2346 16777216.00 nan inf ovf -0.00");
  Serial.println(F("flash"));
  Serial.println("text");
  Serial.println(7);
  Serial.println();
  CHECK(printed(b) == "flash\r\ntext\r\n7\r\n\r\n");
  CHECK(Serial.print(1234) == 4u);
  CHECK(Serial.println(-5) == 4u);
  arduino_sim::end();
}

TEST_CASE("Serial output drains at the baud rate through a 64-byte buffer") {
  BareBoard b;
  arduino_sim::begin(b);
  Serial.begin(115200);  // 86.8 µs per byte (10 bits)
  const std::string sixtyFour(64, 'x');
  Serial.print(sixtyFour.c_str());
  CHECK(b.nowUs() == 0u);  // fits in the buffer: no wait
  CHECK(Serial.availableForWrite() == 0);
  Serial.print(std::string(36, 'y').c_str());  // 100 queued: wait until 36 have gone
  CHECK(b.nowUs() == 3125u);  // ceil(36 * 86.805 µs)
  Serial.flush();
  CHECK(b.nowUs() == 8681u);  // all 100 bytes sent
  CHECK(Serial.availableForWrite() == 64);
  delay(100);
  Serial.print("z");  // an idle UART starts again from now
  Serial.flush();
  CHECK(b.nowUs() == 108681u + 87u);
  arduino_sim::costs().serialTiming = false;
  Serial.print(std::string(500, 'q').c_str());
  Serial.flush();
  CHECK(b.nowUs() == 108768u);
  arduino_sim::costs().serialTiming = true;
  CHECK(arduino_sim::serialOutput().size() == 601u);
  arduino_sim::end();
}

TEST_CASE("Serial input: available, read, peek, parseInt, timeouts in simulated time") {
  BareBoard b;
  arduino_sim::begin(b);
  Serial.begin(115200);
  CHECK(Serial.available() == 0);
  CHECK(Serial.read() == -1);
  b.addSerialInput("ab12\nxyz");
  CHECK(Serial.available() == 8);
  CHECK(Serial.read() == 'a');
  CHECK(Serial.peek() == 'b');
  CHECK(Serial.parseInt() == 12);
  CHECK(Serial.read() == '\n');
  char buf[8] = {};
  CHECK(Serial.readBytes(buf, 3) == 3u);
  CHECK(std::string(buf) == "xyz");
  Serial.setTimeout(50);
  const uint64_t t = b.nowUs();
  CHECK(Serial.readBytes(buf, 2) == 0u);
  CHECK(b.nowUs() - t >= 50000u);
  CHECK(b.nowUs() - t < 52000u);
  CHECK(bool(Serial));
  arduino_sim::end();
}

TEST_CASE("pins: outputs read back, inputs come from the board; 4 us per call") {
  BareBoard b;
  arduino_sim::begin(b);
  pinMode(13, OUTPUT);
  digitalWrite(13, HIGH);
  CHECK(digitalRead(13) == HIGH);
  digitalWrite(13, LOW);
  CHECK(digitalRead(13) == LOW);
  pinMode(12, INPUT_PULLUP);
  CHECK(digitalRead(12) == HIGH);
  b.setDigital(12, 0);
  CHECK(digitalRead(12) == LOW);
  CHECK(b.nowUs() == 8u * 4u);
  arduino_sim::end();
}

TEST_CASE("analogRead: A0..A15 or channel numbers, 112 us, internal reference scales up") {
  ModelsOff off;  // the calls' own costs (the poll and IR work: compute_model_test.cpp)
  BareBoard b;
  arduino_sim::begin(b);
  b.setAnalog(0, 300);
  b.setAnalog(5, 1000);
  CHECK(analogRead(A0) == 300);
  CHECK(analogRead(0) == 300);
  CHECK(analogRead(A5) == 1000);
  CHECK(analogRead(A15) == 0);
  CHECK(b.nowUs() == 4u * 112u);
  analogReference(INTERNAL1V1);
  b.setAnalog(0, 200);
  CHECK(analogRead(A0) == 909);  // 200 * 5 / 1.1
  CHECK(analogRead(A5) == 1023);  // beyond the reference: full scale
  arduino_sim::end();
}

TEST_CASE("random is avr-libc's generator, deterministic per seed; map and the macros") {
  BareBoard b;
  arduino_sim::begin(b);
  CHECK(random(100000) == 16807);  // Park-Miller from the power-up seed 1
  randomSeed(42);
  std::vector<long> a, c;
  for (int i = 0; i < 5; ++i) a.push_back(random(1000));
  randomSeed(42);
  for (int i = 0; i < 5; ++i) c.push_back(random(1000));
  CHECK(a == c);
  for (int i = 0; i < 1000; ++i) {
    const long v = random(-5, 5);
    CHECK(v >= -5);
    CHECK(v < 5);
  }
  CHECK(random(7, 7) == 7);
  CHECK(random(0) == 0);
  CHECK(map(5, 0, 10, 0, 100) == 50);
  CHECK(map(1500, 1000, 2000, -90, 90) == 0);
  CHECK(constrain(15, 0, 10) == 10);
  CHECK(constrain(-3, 0, 10) == 0);
  CHECK(min(3, 4.5) == 3);
  CHECK(max(3, 4.5) == 4.5);
  CHECK(abs(-2.5) == 2.5);
  CHECK(round(2.5) == 3);
  CHECK(sq(3) == 9);
  CHECK(bitRead(0x5, 2) == 1);
  CHECK(highByte(0x1234) == 0x12);
  arduino_sim::end();
}

TEST_CASE("PROGMEM data reads with pgm_read_* and memcpy_P") {
  static const char msg[] PROGMEM = "hello";
  static const uint16_t words[] PROGMEM = {1000, 2000};
  CHECK(pgm_read_byte(msg + 1) == 'e');
  CHECK(pgm_read_word(words + 1) == 2000);
  char buf[6];
  memcpy_P(buf, msg, 6);
  CHECK(std::string(buf) == "hello");
  CHECK(strlen_P(msg) == 5u);
}

TEST_CASE("EEPROM: read, write (3.4 ms each), update, [], get/put over the board's bytes") {
  BareBoard b;
  arduino_sim::begin(b);
  CHECK(EEPROM.length() == 4096);
  CHECK(EEPROM.read(10) == 0xFF);
  EEPROM.write(10, 5);
  CHECK(b.eeprom()[10] == 5);
  CHECK(b.nowUs() == 3400u);
  EEPROM.update(10, 5);  // unchanged: free
  CHECK(b.nowUs() == 3400u);
  EEPROM.update(10, 6);
  CHECK(b.nowUs() == 6800u);
  EEPROM[11] = 7;
  EEPROM[11] += 1;
  CHECK(EEPROM[11] == 8);
  CHECK(uint8_t(EEPROM[11]++) == 8);
  CHECK(EEPROM.read(11) == 9);
  struct Rec {
    uint16_t a;
    float f;
  } in{0xBEEF, 1.5f}, out{};
  EEPROM.put(100, in);
  EEPROM.get(100, out);
  CHECK(out.a == 0xBEEF);
  CHECK(out.f == 1.5f);
  const uint64_t t = b.nowUs();
  EEPROM.put(100, in);  // same bytes: nothing written
  CHECK(b.nowUs() == t);
  EEPROM.write(4096 + 3, 0x42);  // the address wraps
  CHECK(b.eeprom()[3] == 0x42);
  int n = 0;
  for (EERef r : EEPROM)
    if (r.index < 50 && r != 0xFF) ++n;
  CHECK(n == 3);  // bytes 3, 10 and 11
  arduino_sim::end();
}

TEST_CASE("Servo: 1500 us at attach, clamping, angles, detach stops the pulses") {
  ModelsOff off;
  BareBoard b;
  arduino_sim::begin(b);
  Servo s;
  s.writeMicroseconds(1600);  // before attach: remembered, not sent
  CHECK(b.servoLog().empty());
  s.attach(7);
  REQUIRE(b.servoLog().size() == 1u);
  CHECK(b.lastPulseUs(7) == 1600);
  CHECK(s.attached());
  s.writeMicroseconds(3000);
  CHECK(b.lastPulseUs(7) == 2400);
  s.write(90);
  CHECK(b.lastPulseUs(7) == 1472);
  CHECK(s.read() == 90);
  s.write(0);
  CHECK(b.lastPulseUs(7) == 544);
  delay(20);
  s.detach();
  CHECK_FALSE(s.attached());
  CHECK(b.lastPulseUs(7) == 0);
  CHECK(b.servoLog().back().timeUs == 20000u);
  s.writeMicroseconds(1700);  // detached: not sent
  CHECK(b.lastPulseUs(7) == 0);
  Servo t;
  t.attach(6, 1000, 2000);
  CHECK(b.lastPulseUs(6) == 1500);
  t.writeMicroseconds(900);
  CHECK(b.lastPulseUs(6) == 1000);
  t.write(180);
  CHECK(b.lastPulseUs(6) == 2000);
  CHECK(t.readMicroseconds() == 2000);
  arduino_sim::end();
}

TEST_CASE("Wire: a repeated-start register read is one FakeI2cBus read; writes; codes") {
  ModelsOff off;
  BareBoard b;
  Regs dev;
  b.i2c().attach(0x68, &dev);
  arduino_sim::begin(b);
  Wire.begin();
  Wire.setClock(400000);
  Wire.beginTransmission(0x68);
  Wire.write(0x75);
  CHECK(Wire.endTransmission(false) == 0);
  CHECK(Wire.requestFrom(0x68, 1) == 1);
  CHECK(Wire.available() == 1);
  CHECK(Wire.read() == 0x68);
  CHECK(Wire.read() == -1);
  CHECK(b.i2c().transfers() == 1u);
  CHECK(b.i2c().lastTransfer().kind == encoderless::fakes::FakeI2cBus::Transfer::Read);
  CHECK(b.nowUs() == 100u);  // (2 + 2 bytes) x 25 µs at 400 kHz
  // A register write: register byte + data.
  Wire.beginTransmission(0x68);
  Wire.write(0x6B);
  Wire.write(0x01);
  Wire.write(0x02);
  CHECK(Wire.endTransmission() == 0);
  CHECK(dev.r[0x6B] == 0x01);
  CHECK(dev.r[0x6C] == 0x02);
  // Nobody at 0x50: address NACK, at the select and at a bare request.
  Wire.beginTransmission(0x50);
  Wire.write(0x00);
  CHECK(Wire.endTransmission(false) == 2);
  CHECK(Wire.requestFrom(0x50, 4) == 0);
  Wire.beginTransmission(0x50);
  CHECK(Wire.endTransmission() == 2);  // address-only probe
  Wire.beginTransmission(0x68);
  CHECK(Wire.endTransmission() == 0);
  // An injected NACK on a present device is a data NACK.
  b.i2c().failNext(1, Status::BusNack);
  Wire.beginTransmission(0x68);
  Wire.write(0x6B);
  Wire.write(0x00);
  CHECK(Wire.endTransmission() == 3);
  b.i2c().failNext(1, Status::BusError);
  Wire.beginTransmission(0x68);
  Wire.write(0x6B);
  Wire.write(0x00);
  CHECK(Wire.endTransmission() == 4);
  arduino_sim::end();
}

TEST_CASE("Wire: 32-byte buffers, 5-argument requestFrom, 100 kHz costs more") {
  ModelsOff off;
  BareBoard b;
  Regs dev;
  for (int i = 0; i < 40; ++i) dev.r[i] = uint8_t(i + 1);
  b.i2c().attach(0x68, &dev);
  arduino_sim::begin(b);
  Wire.begin();  // 100 kHz
  Wire.beginTransmission(0x68);
  Wire.write(0x00);
  Wire.endTransmission(false);
  CHECK(Wire.requestFrom(0x68, 40) == 32);  // clamped to the buffer
  CHECK(Wire.available() == 32);
  CHECK(b.nowUs() == 35u * 92u + 35u / 2u);  // 35 bytes x 92.5 µs
  CHECK(Wire.requestFrom(uint8_t(0x68), uint8_t(2), uint32_t(0x10), uint8_t(1), uint8_t(1)) == 2);
  CHECK(Wire.read() == 0x11);
  Wire.beginTransmission(0x68);
  size_t accepted = 0;
  for (int i = 0; i < 40; ++i) accepted += Wire.write(uint8_t(i));
  CHECK(accepted == 32u);
  CHECK(Wire.getWriteError() != 0);
  Wire.clearWriteError();
  CHECK(Wire.endTransmission() == 0);
  arduino_sim::end();
}

TEST_CASE("Wire timeout: a stuck bus ends in code 5 and the flag with setWireTimeout, halts without") {
  BareBoard b;
  Regs dev;
  b.i2c().attach(0x68, &dev);
  arduino_sim::begin(b);
  Wire.begin();
  Wire.setWireTimeout(3000, true);
  b.i2c().setStuck(true);
  const uint64_t t = b.nowUs();
  Wire.beginTransmission(0x68);
  Wire.write(0x75);
  CHECK(Wire.endTransmission(false) == 5);
  CHECK(Wire.getWireTimeoutFlag());
  CHECK(b.nowUs() - t >= 3000u);
  Wire.clearWireTimeoutFlag();
  CHECK_FALSE(Wire.getWireTimeoutFlag());
  CHECK(Wire.requestFrom(0x68, 1) == 0);
  CHECK(Wire.getWireTimeoutFlag());
  Wire.setWireTimeout(0, false);
  Wire.beginTransmission(0x68);
  Wire.write(0x75);
  CHECK_THROWS_AS(Wire.endTransmission(), arduino_sim::SketchHalted);
  arduino_sim::end();
}

TEST_CASE("the run stops at the time limit wherever the sketch waits") {
  BareBoard b;
  static int loops;
  loops = 0;
  arduino_sim::RunOptions o;
  o.seconds = 2.5;
  arduino_sim::RunResult r = arduino_sim::run(
      b, [] { Serial.begin(115200); }, [] { ++loops; delay(1000); }, o);
  CHECK(r.timeLimit);
  CHECK(r.reason == "time limit");
  CHECK(r.simUs == 2500000u);
  CHECK(r.loops == 2u);  // the third loop() was inside its delay at 2.5 s
  CHECK(loops == 3);
  // A setup() that never returns is stopped too.
  o.seconds = 0.5;
  r = arduino_sim::run(
      b, [] { for (;;) (void)micros(); }, [] {}, o);
  CHECK(r.timeLimit);
  CHECK(r.simUs == 3000000u);  // the board's clock continues from the previous run
}

TEST_CASE("the run stops on printed text, a loop count, or a condition") {
  BareBoard b;
  arduino_sim::RunOptions o;
  o.seconds = 100;
  o.untilOutput = "tick 3";
  static int n;
  n = 0;
  arduino_sim::RunResult r = arduino_sim::run(
      b, [] { Serial.begin(9600); },
      [] {
        Serial.print("tick ");
        Serial.println(++n);
        delay(10);
      },
      o);
  CHECK_FALSE(r.timeLimit);
  CHECK(r.reason == "output 'tick 3'");
  CHECK(n == 3);
  CHECK(arduino_sim::serialOutput() == "tick 1\r\ntick 2\r\ntick 3\r\n");
  o.untilOutput.clear();
  o.maxLoops = 5;
  r = arduino_sim::run(b, [] {}, [] { delay(1); }, o);
  CHECK(r.loops == 5u);
  CHECK(r.reason == "loop limit");
  o.maxLoops = 0;
  static int after;
  after = 0;
  o.afterLoop = [] { ++after; };
  const uint64_t t0 = b.nowUs();
  o.stopWhen = [&b, t0] { return b.nowUs() >= t0 + 50000; };
  r = arduino_sim::run(b, [] {}, [] { delay(1); }, o);
  CHECK(r.reason == "stop condition");
  CHECK(after >= 49);
  CHECK(after <= 51);
  // A sketch that would hang on hardware ends the run as halted.
  arduino_sim::RunOptions h;
  h.seconds = 1;
  b.i2c().setStuck(true);
  r = arduino_sim::run(
      b,
      [] {
        Wire.begin();
        Wire.beginTransmission(0x68);
        Wire.write(0x75);
        Wire.endTransmission();
      },
      [] {}, h);
  CHECK(r.halted);
  CHECK(r.reason.find("stuck") != std::string::npos);
}

TEST_CASE("an idle loop() still lets simulated time pass (1 us per loop call)") {
  BareBoard b;
  arduino_sim::RunOptions o;
  o.seconds = 0.01;
  const arduino_sim::RunResult r = arduino_sim::run(b, [] {}, [] {}, o);
  CHECK(r.loops == 10000u);
}
