#include <doctest/doctest.h>
#include <stdint.h>

#include "fakes/fake_analog.h"
#include "fakes/fake_eeprom.h"

using encoderless::fakes::FakeAnalog;
using encoderless::fakes::FakeEeprom;

TEST_CASE("fake analog: fixed value, volts, clamping") {
  FakeAnalog a;
  CHECK(a.maxRaw() == 1023);
  CHECK(a.referenceVolts() == 5.0f);
  CHECK(a.readRaw() == 0);
  a.setRaw(512);
  CHECK(a.readRaw() == 512);
  CHECK(a.readRaw() == 512);
  a.setRaw(5000);
  CHECK(a.readRaw() == 1023);
  a.setVolts(2.5f);
  CHECK(a.readRaw() == 512);
  a.setVolts(-1.0f);
  CHECK(a.readRaw() == 0);
  a.setVolts(9.0f);
  CHECK(a.readRaw() == 1023);
  FakeAnalog b(3.3f, 4095);
  b.setVolts(1.65f);
  CHECK(b.readRaw() == 2048);
  CHECK(a.reads() == 7u);
}

TEST_CASE("fake analog: scripted sequence, last repeats or loops") {
  FakeAnalog a;
  a.setScript({100, 200, 300});
  CHECK(a.readRaw() == 100);
  CHECK(a.readRaw() == 200);
  CHECK(a.readRaw() == 300);
  CHECK(a.readRaw() == 300);
  a.setScript({1, 2}, true);
  CHECK(a.readRaw() == 1);
  CHECK(a.readRaw() == 2);
  CHECK(a.readRaw() == 1);
  a.setRaw(7);  // back to a fixed value
  CHECK(a.readRaw() == 7);
}

TEST_CASE("fake eeprom: erased, read-compare-write, wear counts") {
  FakeEeprom e(64);
  CHECK(e.size() == 64);
  CHECK(e.read(0) == 0xFF);
  CHECK(e.read(64) == 0xFF);  // past the end
  CHECK(e.write(3, 0x12));
  CHECK(e.read(3) == 0x12);
  CHECK(e.write(3, 0x12));  // unchanged: no physical write
  CHECK(e.writeCount(3) == 1u);
  CHECK(e.write(3, 0x13));
  CHECK(e.writeCount(3) == 2u);
  CHECK(e.totalWrites() == 2u);
  CHECK_FALSE(e.write(64, 1));
}

TEST_CASE("fake eeprom: power cut after N written bytes") {
  FakeEeprom e(32);
  e.cutPowerAfter(3);
  for (uint16_t i = 0; i < 3; ++i) CHECK(e.write(i, uint8_t(i + 1)));
  CHECK_FALSE(e.powerLost());
  CHECK_FALSE(e.write(3, 4));  // the 4th is lost and reported
  CHECK(e.powerLost());
  CHECK_FALSE(e.write(4, 5));
  CHECK(e.write(5, 0xFF));  // already erased there: nothing to write, nothing lost
  CHECK(e.lostWrites() == 2u);
  CHECK(e.read(2) == 3);
  CHECK(e.read(3) == 0xFF);
  CHECK(e.read(4) == 0xFF);
  e.restorePower();
  CHECK(e.write(3, 4));
  CHECK(e.read(3) == 4);
  CHECK(e.totalWrites() == 4u);
}

TEST_CASE("fake eeprom: a torn write leaves the interrupted byte erased") {
  FakeEeprom e(8);
  e.fill(0x00);
  e.cutPowerAfter(1, true);
  CHECK(e.write(0, 0xAA));
  CHECK_FALSE(e.write(1, 0xBB));
  CHECK(e.read(1) == 0xFF);
  CHECK_FALSE(e.write(2, 0xCC));
  CHECK(e.read(2) == 0x00);  // later bytes are simply not written
  e.cutPowerAfter(0);
  CHECK_FALSE(e.write(3, 1));
  CHECK(e.lostWrites() == 1u);
}
