#include <doctest/doctest.h>
#include <math.h>

#include <initializer_list>

#include "encoderless/motor/servo_map.h"

using namespace encoderless;

namespace {
// A servo like the GNBot's: pulses below the band turn the robot CCW.
ServoMap gnbotLike() {
  ServoMap m;
  const ServoDirection pos = {1445.0f, 1300.0f, 1.2f};
  const ServoDirection neg = {1500.0f, 1650.0f, -1.1f};
  REQUIRE(isOk(m.set(pos, neg)));
  return m;
}
}  // namespace

TEST_CASE("an empty map is invalid and always says stop") {
  ServoMap m;
  CHECK_FALSE(m.valid());
  const ServoCommand c = m.toPulse(0.5f);
  CHECK(c.stop);
  CHECK(m.sign() == 0);
  CHECK(m.rateAt(1300.0f) == 0.0f);
}

TEST_CASE("zero and tiny requests map to stop at the middle of the dead band") {
  const ServoMap m = gnbotLike();
  CHECK(m.stopPulseUs() == 1473);  // (1445 + 1500) / 2 rounded
  for (float w : {0.0f, 0.0005f, -0.0009f, NAN}) {
    const ServoCommand c = m.toPulse(w);
    CHECK(c.stop);
    CHECK_FALSE(c.saturated);
    CHECK(c.pulseUs == m.stopPulseUs());
  }
}

TEST_CASE("requests inside the linear region follow the line, both directions") {
  const ServoMap m = gnbotLike();
  CHECK(m.sign() == -1);
  ServoCommand c = m.toPulse(0.6f);  // half of 1.2 -> halfway from 1445 to 1300
  CHECK_FALSE(c.stop);
  CHECK_FALSE(c.saturated);
  CHECK(c.pulseUs == 1373);  // 1372.5 rounds away from zero
  c = m.toPulse(-0.55f);     // half of -1.1 -> halfway from 1500 to 1650
  CHECK(c.pulseUs == 1575);
  c = m.toPulse(1.2f);
  CHECK(c.pulseUs == 1300);
  CHECK_FALSE(c.saturated);
}

TEST_CASE("requests past the linear region are clamped to its top and flagged") {
  const ServoMap m = gnbotLike();
  ServoCommand c = m.toPulse(5.0f);
  CHECK(c.saturated);
  CHECK(c.pulseUs == 1300);
  c = m.toPulse(-1.2f);
  CHECK(c.saturated);
  CHECK(c.pulseUs == 1650);
  CHECK(m.maxPositiveRadS() == doctest::Approx(1.2f));
  CHECK(m.maxNegativeRadS() == doctest::Approx(-1.1f));
}

TEST_CASE("the model rate inverts the pulse map and is flat in the dead band") {
  const ServoMap m = gnbotLike();
  for (float w = -1.05f; w <= 1.15f; w += 0.1f) {
    const ServoCommand c = m.toPulse(w);
    if (c.stop) continue;
    // one µs of rounding is at most |slope| = 1.2/145 rad/s
    CHECK(m.rateAt(float(c.pulseUs)) == doctest::Approx(w).epsilon(0.0).scale(1.0).epsilon(0.01));
  }
  CHECK(m.rateAt(1470.0f) == 0.0f);
  bool sat = false;
  CHECK(m.rateAt(1000.0f, &sat) == doctest::Approx(1.2f));
  CHECK(sat);
  CHECK(m.rateAt(2000.0f, &sat) == doctest::Approx(-1.1f));
  CHECK(sat);
  m.rateAt(1400.0f, &sat);
  CHECK_FALSE(sat);
}

TEST_CASE("a mirrored servo learns the opposite sign") {
  ServoMap m;
  const ServoDirection pos = {1510.0f, 1700.0f, 1.3f};
  const ServoDirection neg = {1440.0f, 1280.0f, -1.25f};
  REQUIRE(isOk(m.set(pos, neg)));
  CHECK(m.sign() == 1);
  CHECK(m.toPulse(0.65f).pulseUs == 1605);
  CHECK(m.toPulse(-0.625f).pulseUs == 1360);
}

TEST_CASE("inconsistent directions are rejected and leave the map unchanged") {
  ServoMap m = gnbotLike();
  const ServoDirection a = {1445.0f, 1300.0f, 1.2f};
  const ServoDirection sameSide = {1440.0f, 1290.0f, -1.1f};  // both below the band
  CHECK(int(m.set(a, sameSide)) == int(Status::InvalidArgument));
  const ServoDirection bothPositive = {1500.0f, 1650.0f, 1.1f};
  CHECK(int(m.set(a, bothPositive)) == int(Status::InvalidArgument));
  const ServoDirection crossed = {1430.0f, 1650.0f, -1.1f};  // negative line starts below positive zero... on its far side
  const ServoDirection posHigh = {1500.0f, 1300.0f, 1.2f};
  CHECK(int(m.set(posHigh, crossed)) == int(Status::InvalidArgument));
  const ServoDirection degenerate = {1500.0f, 1500.2f, -1.1f};
  CHECK(int(m.set(a, degenerate)) == int(Status::InvalidArgument));
  CHECK(m.toPulse(0.6f).pulseUs == 1373);  // still the old map
}

TEST_CASE("the thesis's two-point line puts the zero at the x-intercept") {
  // (1435 µs, 0.15 rad/s) and (1300 µs, 1.2 rad/s): slope -1.05/135 per µs, zero at 1435 + 0.15*135/1.05
  const ServoDirection d = ServoMap::lineThrough(1435.0f, 0.15f, 1300.0f, 1.2f);
  REQUIRE(d.valid());
  CHECK(d.zeroPulseUs == doctest::Approx(1435.0f + 0.15f * 135.0f / 1.05f));
  CHECK(d.topPulseUs == 1300.0f);
  CHECK(d.topRateRadS == 1.2f);
  CHECK(d.slopeRadSPerUs() == doctest::Approx(-1.05f / 135.0f));
  // points that do not make a rising line are refused
  CHECK_FALSE(ServoMap::lineThrough(1435.0f, 0.15f, 1300.0f, -1.2f).valid());
  CHECK_FALSE(ServoMap::lineThrough(1435.0f, 1.3f, 1300.0f, 1.2f).valid());
  CHECK_FALSE(ServoMap::lineThrough(1300.0f, 0.15f, 1300.0f, 1.2f).valid());
}

TEST_CASE("a pulse is the line's zero + omega x (us per rad/s), rounded to whole us, over the whole line") {
  // The map keeps zero + 0.5 and the slope's inverse; the pulses must be those of the plain
  // formula, rounded once, for fractional zero pulses too.
  ServoMap m;
  const ServoDirection pos = {1446.37f, 1297.8f, 1.234f};
  const ServoDirection neg = {1503.61f, 1661.2f, -1.071f};
  REQUIRE(isOk(m.set(pos, neg)));
  int checked = 0;
  for (const ServoDirection* d : {&pos, &neg}) {
    const float usPerRadS = (d->topPulseUs - d->zeroPulseUs) / d->topRateRadS;
    for (int i = 4; i <= 4000; ++i) {  // from just past the stop threshold (0.001 rad/s)
      const float w = d->topRateRadS * float(i) / 4000.0f;
      const ServoCommand c = m.toPulse(w);
      REQUIRE_FALSE(c.stop);
      CHECK(c.pulseUs == uint16_t(d->zeroPulseUs + w * usPerRadS + 0.5f));
      ++checked;
    }
  }
  CHECK(checked == 2 * 3997);
}
