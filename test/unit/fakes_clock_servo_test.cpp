#include <doctest/doctest.h>
#include <stdint.h>

#include "encoderless/core/timing.h"
#include "fakes/fake_clock.h"
#include "fakes/fake_servo.h"

using encoderless::elapsedUs;
using encoderless::fakes::FakeClock;
using encoderless::fakes::FakeServo;

TEST_CASE("fake clock: set, advance, wrap, step per read") {
  FakeClock c(0xFFFFFF00u);
  CHECK(c.micros() == 0xFFFFFF00u);
  c.advance(0x200);
  CHECK(c.now() == 0x00000100u);  // wrapped like micros()
  CHECK(elapsedUs(c.micros(), 0xFFFFFF00u) == 512u);
  c.set(10);
  c.setStepPerRead(4);
  CHECK(c.micros() == 10u);
  CHECK(c.micros() == 14u);
  CHECK(c.now() == 18u);
  CHECK(c.reads() == 4u);
}

TEST_CASE("fake clock with a step lets a polling loop end") {
  FakeClock c(0, 8);
  const uint32_t start = c.micros();
  int polls = 0;
  while (elapsedUs(c.micros(), start) < 1000u) ++polls;
  CHECK(polls == 124);
}

TEST_CASE("fake servo records timed commands") {
  FakeClock c(1000);
  FakeServo s(c);
  CHECK_FALSE(s.active());
  CHECK(s.pulseUs() == 0);
  s.writeMicroseconds(1500);
  c.advance(20000);
  s.writeMicroseconds(1700);
  c.advance(5000);
  s.stop();
  CHECK_FALSE(s.active());
  CHECK(s.pulseUs() == 0);
  REQUIRE(s.history().size() == 3);
  CHECK(s.history()[0].timeUs == 1000u);
  CHECK(s.history()[0].pulseUs == 1500);
  CHECK(s.history()[1].timeUs == 21000u);
  CHECK(s.history()[2].stopped);
  CHECK(s.history()[2].timeUs == 26000u);
  CHECK(s.writes() == 2);
  CHECK(s.at(500).stopped);  // before anything
  CHECK(s.at(1000).pulseUs == 1500);
  CHECK(s.at(20999).pulseUs == 1500);
  CHECK(s.at(21000).pulseUs == 1700);
  CHECK(s.at(30000).stopped);
  s.writeMicroseconds(1300);
  CHECK(s.active());
  CHECK(s.pulseUs() == 1300);
  s.clearHistory();
  CHECK(s.history().empty());
}
