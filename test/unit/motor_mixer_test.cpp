#include <doctest/doctest.h>
#include <math.h>

#include <initializer_list>

#include "encoderless/motor/mixer.h"

using namespace encoderless;

namespace {

// Records what the mixer did to it (models the ServoOutput seam).
struct RecordingServo {
  uint16_t pulseUs = 0;
  bool pulsing = false;
  int writes = 0, stops = 0;
  void writeMicroseconds(uint16_t us) {
    pulseUs = us;
    pulsing = true;
    ++writes;
  }
  void stop() {
    pulsing = false;
    ++stops;
  }
  bool active() const { return pulsing; }
};

ServoMap makeMap(float pos, float neg) {
  ServoMap m;
  const ServoDirection p = {1445.0f, 1300.0f, pos};
  const ServoDirection n = {1500.0f, 1650.0f, neg};
  REQUIRE(isOk(m.set(p, n)));
  return m;
}

const float kDegPerRadF = 57.2957795f;

}  // namespace

TEST_CASE("straight ahead: the two contributions cancel, so the robot does not turn") {
  const ServoMap l = makeMap(1.2f, -1.1f), r = makeMap(1.3f, -1.0f);
  const MixResult m = mixRates(l, r, 0.5f, 0.0f);
  CHECK(m.valid);
  CHECK(m.leftRadS == doctest::Approx(-0.5f));  // left wheel forward turns the robot clockwise
  CHECK(m.rightRadS == doctest::Approx(0.5f));
  CHECK(m.leftRadS + m.rightRadS == doctest::Approx(0.0f));
  CHECK_FALSE(m.saturated());
  CHECK(m.speedScale == 1.0f);
}

TEST_CASE("pure turn: each wheel gives half of the yaw rate (omega = omegaL + omegaR)") {
  const ServoMap l = makeMap(1.2f, -1.1f), r = makeMap(1.3f, -1.0f);
  const MixResult m = mixRates(l, r, 0.0f, 60.0f);
  CHECK(m.leftRadS == doctest::Approx(0.5f * 60.0f / kDegPerRadF));
  CHECK(m.rightRadS == doctest::Approx(m.leftRadS));
  CHECK((m.leftRadS + m.rightRadS) * kDegPerRadF == doctest::Approx(60.0f));
  CHECK(m.yawRateDps == doctest::Approx(60.0f));
}

TEST_CASE("a yaw rate inside the limits is delivered as asked, to the bit") {
  const ServoMap l = makeMap(1.2f, -1.1f), r = makeMap(1.3f, -1.0f);
  for (float dps : {37.3f, -12.9f, 0.0f, -0.0f, 68.7f, -57.2f}) {
    const MixResult m = mixRates(l, r, 0.3f, dps);
    CHECK_FALSE(m.yawSaturated);
    CHECK(m.yawRateDps == dps);
  }
  // just past the tighter limit on each side: clamped, to that limit
  CHECK(mixRates(l, r, 0.0f, 2.0f * 1.2f * kDegPerRadF * 1.001f).yawSaturated);
  CHECK(mixRates(l, r, 0.0f, -2.0f * 1.0f * kDegPerRadF * 1.001f).rightRadS == -1.0f);
  CHECK_FALSE(mixRates(l, r, 0.0f, -2.0f * 1.0f * kDegPerRadF * 0.999f).yawSaturated);
}

TEST_CASE("a yaw rate beyond both wheels' linear regions is clamped and reported") {
  const ServoMap l = makeMap(1.2f, -1.1f), r = makeMap(1.3f, -1.0f);
  MixResult m = mixRates(l, r, 0.0f, 500.0f);
  CHECK(m.yawSaturated);
  CHECK(m.leftRadS == doctest::Approx(1.2f));  // the weaker positive side limits both
  CHECK(m.yawRateDps == doctest::Approx(2.4f * kDegPerRadF));
  m = mixRates(l, r, 0.0f, -500.0f);
  CHECK(m.yawSaturated);
  CHECK(m.rightRadS == doctest::Approx(-1.0f));
  CHECK(maxYawRateDps(l, r) == doctest::Approx(2.0f * kDegPerRadF));
}

TEST_CASE("heading keeps priority: the forward part is scaled back, the yaw rate is delivered") {
  const ServoMap l = makeMap(1.2f, -1.1f), r = makeMap(1.3f, -1.0f);
  // forward 1.0 with a yaw share of 0.5 rad/s per wheel: right would need 1.5 > 1.3
  const float yawDps = 1.0f * kDegPerRadF;
  const MixResult m = mixRates(l, r, 1.0f, yawDps);
  CHECK_FALSE(m.yawSaturated);
  CHECK(m.speedScaled);
  CHECK(m.saturated());
  CHECK(m.yawRateDps == doctest::Approx(yawDps));
  CHECK(m.leftRadS + m.rightRadS == doctest::Approx(1.0f));  // the yaw rate is intact
  CHECK(m.rightRadS == doctest::Approx(1.3f));                // right wheel at the top of its region
  CHECK(m.forwardRadS == doctest::Approx(0.8f));
  CHECK(m.speedScale == doctest::Approx(0.8f));
  // backward with a right turn: left needs y + |c|, checked against its positive limit
  const MixResult b = mixRates(l, r, -1.0f, -yawDps);
  CHECK(b.speedScaled);
  CHECK(b.leftRadS + b.rightRadS == doctest::Approx(-1.0f));
  CHECK(b.forwardRadS == doctest::Approx(-0.5f));  // right: -0.5 - s*1 >= -1.0
}

TEST_CASE("forward limits come from the two wheels' matching directions") {
  const ServoMap l = makeMap(1.2f, -1.1f), r = makeMap(1.3f, -1.0f);
  CHECK(maxForwardRadS(l, r) == doctest::Approx(1.1f));
  CHECK(maxForwardRadS(l, r, true) == doctest::Approx(1.0f));
  CHECK(mixRates(l, r, 1.1f, 0).speedScale == doctest::Approx(1.0f));
  CHECK(mixRates(l, r, 1.2f, 0).speedScaled);
}

TEST_CASE("invalid maps or non-finite commands stop the robot") {
  const ServoMap l = makeMap(1.2f, -1.1f), bad;
  MixResult m = mixRates(l, bad, 0.5f, 10.0f);
  CHECK_FALSE(m.valid);
  CHECK(m.leftRadS == 0.0f);
  m = mixRates(l, l, NAN, INFINITY);
  CHECK(m.valid);
  CHECK(m.leftRadS == 0.0f);
  CHECK(m.rightRadS == 0.0f);
  CHECK(maxYawRateDps(l, bad) == 0.0f);
}

TEST_CASE("the mixer writes pulses through the servo seam and stops pulses for zero") {
  RecordingServo ls, rs;
  Mixer<RecordingServo, RecordingServo> mixer(ls, rs);
  mixer.drive(0.5f, 0.0f);  // no maps yet
  CHECK_FALSE(ls.active());
  CHECK_FALSE(rs.active());
  CHECK(mixer.maxYawRateDps() == 0.0f);
  mixer.setMaps(makeMap(1.2f, -1.1f), makeMap(1.3f, -1.0f));
  CHECK(mixer.maxYawRateDps() == maxYawRateDps(mixer.leftMap(), mixer.rightMap()));  // kept by setMaps()
  CHECK(mixer.maxYawRateDps() == doctest::Approx(2.0f * kDegPerRadF));
  mixer.setMaps(makeMap(1.2f, -1.1f), makeMap(1.2f, -1.1f));
  CHECK(mixer.maxYawRateDps() == doctest::Approx(2.2f * kDegPerRadF));
  const MixResult m = mixer.drive(0.55f, 0.0f);
  CHECK_FALSE(m.saturated());
  CHECK(ls.active());
  CHECK(rs.active());
  CHECK(ls.pulseUs == 1575);  // -0.55 = half of the negative line from 1500 to 1650
  CHECK(rs.pulseUs == 1379);  // +0.55 -> 1445 + (0.55/1.2)*(1300-1445) = 1378.5
  mixer.stop();
  CHECK_FALSE(ls.active());
  CHECK_FALSE(rs.active());
  CHECK(mixer.leftCommand().stop);
  // one wheel alone, the other stopped (response-curve experiment)
  CHECK_FALSE(mixer.driveSingle(true, 0.6f));
  CHECK(ls.active());
  CHECK(ls.pulseUs == 1373);
  CHECK_FALSE(rs.active());
  CHECK(mixer.driveSingle(false, -3.0f));
  CHECK(rs.pulseUs == 1650);
  CHECK_FALSE(ls.active());
}

TEST_CASE("the forward part is cut exactly where the plain room test cuts it, to the bit") {
  // mixInto skips the room arithmetic below half the smallest limit: it must never change a result.
  const ServoMap l = makeMap(1.2f, -1.1f), r = makeMap(1.3f, -1.0f);
  const float lp = 1.2f, ln = -1.1f, rp = 1.3f, rn = -1.0f;
  int cut = 0, kept = 0;
  uint32_t seed = 12345u;
  for (int k = 0; k < 20000; ++k) {
    seed = seed * 1664525u + 1013904223u;
    // commands and yaw shares spread over 0..1.6 rad/s, many of them near half the smallest limit
    const float c = (float(seed >> 8) / 16777216.0f - 0.5f) * (k & 1 ? 3.2f : 1.1f);
    seed = seed * 1664525u + 1013904223u;
    const float yawDps = (float(seed >> 8) / 16777216.0f - 0.5f) * (k & 2 ? 160.0f : 60.0f);
    const MixResult m = mixRates(l, r, c, yawDps);
    if (m.yawSaturated) continue;
    const float y = (0.5f * kRadPerDeg) * yawDps;
    const float room = c > 0.0f ? fminf(y - ln, rp - y) : fminf(lp - y, y - rn);
    const bool plainCut = room < fabsf(c);
    CHECK(m.speedScaled == plainCut);
    CHECK(m.forwardRadS == (plainCut ? (fmaxf(room, 0.0f) / fabsf(c)) * c : c));
    (plainCut ? cut : kept)++;
  }
  CHECK(cut > 1000);
  CHECK(kept > 1000);
}
