#include <doctest/doctest.h>
#include <math.h>

#include "encoderless/core/angle.h"

using namespace encoderless;

TEST_CASE("degrees and radians convert both ways") {
  CHECK(degToRad(180.0f) == doctest::Approx(3.14159265f));
  CHECK(degToRad(-90.0f) == doctest::Approx(-1.5707963f));
  CHECK(radToDeg(kPi) == doctest::Approx(180.0f));
  CHECK(radToDeg(1.0f) == doctest::Approx(57.29578f));
  for (float d = -720.0f; d <= 720.0f; d += 37.5f) CHECK(radToDeg(degToRad(d)) == doctest::Approx(d).epsilon(1e-6));
  static_assert(degToRad(0.0f) == 0.0f, "constexpr");
}

TEST_CASE("wrapDeg180 maps onto (-180, 180] at the seam") {
  CHECK(wrapDeg180(180.0f) == 180.0f);
  CHECK(wrapDeg180(-180.0f) == 180.0f);
  CHECK(wrapDeg180(540.0f) == 180.0f);
  CHECK(wrapDeg180(-540.0f) == 180.0f);
  CHECK(wrapDeg180(-190.0f) == doctest::Approx(170.0f));
  CHECK(wrapDeg180(190.0f) == doctest::Approx(-170.0f));
  CHECK(wrapDeg180(0.0f) == 0.0f);
  CHECK(wrapDeg180(360.0f) == 0.0f);
  CHECK(wrapDeg180(-179.5f) == -179.5f);
  CHECK(wrapDeg180(1080.0f + 45.0f) == doctest::Approx(45.0f));
  CHECK(wrapDeg180(-1080.0f - 45.0f) == doctest::Approx(-45.0f));
  // Every result lies in (-180, 180] and differs from the input by a multiple of 360.
  for (float d = -2000.0f; d <= 2000.0f; d += 0.75f) {
    const float w = wrapDeg180(d);
    CHECK(w > -180.0f);
    CHECK(w <= 180.0f);
    const float turns = (d - w) / 360.0f;
    CHECK(fabsf(turns - roundf(turns)) < 1e-4f);
  }
}

TEST_CASE("wrapRadPi maps onto (-pi, pi]") {
  CHECK(wrapRadPi(kPi) == doctest::Approx(kPi));
  CHECK(wrapRadPi(-kPi) == doctest::Approx(kPi));
  CHECK(wrapRadPi(3.0f * kPi) == doctest::Approx(kPi));
  CHECK(wrapRadPi(kPi + 0.1f) == doctest::Approx(-kPi + 0.1f));
  CHECK(wrapRadPi(-kPi - 0.1f) == doctest::Approx(kPi - 0.1f));
  for (float r = -20.0f; r <= 20.0f; r += 0.01f) {
    const float w = wrapRadPi(r);
    CHECK(w > -kPi);
    CHECK(w <= kPi + 1e-6f);
  }
}

TEST_CASE("angleDiffDeg is the shortest signed turn") {
  CHECK(angleDiffDeg(10.0f, 350.0f) == doctest::Approx(20.0f));
  CHECK(angleDiffDeg(350.0f, 10.0f) == doctest::Approx(-20.0f));
  CHECK(angleDiffDeg(-179.0f, 179.0f) == doctest::Approx(2.0f));
  CHECK(angleDiffDeg(179.0f, -179.0f) == doctest::Approx(-2.0f));
  CHECK(angleDiffDeg(90.0f, -90.0f) == 180.0f);  // exactly opposite: +180, never -180
  CHECK(angleDiffDeg(-90.0f, 90.0f) == 180.0f);
}

TEST_CASE("the unwrapper continues across the 180 seam") {
  AngleUnwrapper u;
  CHECK(u.update(170.0f) == 170.0f);
  CHECK(u.update(179.0f) == doctest::Approx(179.0f));
  CHECK(u.update(-179.0f) == doctest::Approx(181.0f));
  CHECK(u.update(-170.0f) == doctest::Approx(190.0f));
  CHECK(u.update(179.0f) == doctest::Approx(179.0f));  // and back
  CHECK(u.update(-179.0f) == doctest::Approx(181.0f));
  CHECK(u.value() == doctest::Approx(181.0f));
  u.reset();
  CHECK(u.update(-45.0f) == -45.0f);  // after reset the first sample is taken as is
}

TEST_CASE("three left turns read 1080 and three right turns -1080") {
  for (int dir = -1; dir <= 1; dir += 2) {
    AngleUnwrapper u;
    float cont = 0.0f;
    float truth = 0.0f;
    u.update(0.0f);
    for (int i = 0; i < 3 * 36; ++i) {
      truth += float(dir) * 10.0f;
      cont = u.update(wrapDeg180(truth));  // what a DMP would report
    }
    CHECK(cont == doctest::Approx(float(dir) * 1080.0f).epsilon(1e-5));
  }
}

TEST_CASE("unwrapper with steps just under 180 deg still follows the turn") {
  AngleUnwrapper u;
  float truth = 5.0f;
  u.update(truth);
  for (int i = 0; i < 20; ++i) {
    truth += 170.0f;
    u.update(wrapDeg180(truth));
  }
  CHECK(u.value() == doctest::Approx(truth).epsilon(1e-5));
}
