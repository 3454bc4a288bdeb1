#include <doctest/doctest.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "encoderless/core/numeric.h"

using namespace encoderless;

TEST_CASE("clamp limits to [lo, hi]") {
  CHECK(clamp(5, 0, 10) == 5);
  CHECK(clamp(-5, 0, 10) == 0);
  CHECK(clamp(15, 0, 10) == 10);
  CHECK(clamp(1.5f, -1.0f, 1.0f) == 1.0f);
  CHECK(clamp(uint16_t(2100), uint16_t(1000), uint16_t(2000)) == 2000);
  CHECK(clamp(uint16_t(900), uint16_t(1000), uint16_t(2000)) == 1000);
  static_assert(clamp(3, 0, 2) == 2, "constexpr");
}

TEST_CASE("min, max, abs and sign") {
  CHECK(minOf(3, -4) == -4);
  CHECK(maxOf(3, -4) == 3);
  CHECK(minOf(2.5f, 2.25f) == 2.25f);
  CHECK(absOf(-7) == 7);
  CHECK(absOf(7.5f) == 7.5f);
  CHECK(absOf(int32_t(-100000)) == 100000);
  CHECK(signOf(-0.1f) == -1);
  CHECK(signOf(0.0f) == 0);
  CHECK(signOf(42) == 1);
}

TEST_CASE("isFiniteF rejects NaN and infinities") {
  CHECK(isFiniteF(0.0f));
  CHECK(isFiniteF(-3.4e38f));
  CHECK_FALSE(isFiniteF(NAN));
  CHECK_FALSE(isFiniteF(INFINITY));
  CHECK_FALSE(isFiniteF(-INFINITY));
  volatile float zero = 0.0f;
  CHECK_FALSE(isFiniteF(zero / zero));
}

TEST_CASE("lerp") {
  CHECK(lerp(10.0f, 20.0f, 0.0f) == 10.0f);
  CHECK(lerp(10.0f, 20.0f, 1.0f) == 20.0f);
  CHECK(lerp(10.0f, 20.0f, 0.25f) == doctest::Approx(12.5f));
  CHECK(lerp(-1.0f, 1.0f, 0.5f) == doctest::Approx(0.0f));
}

TEST_CASE("twice is x + x to the bit, normal values and the edge cases alike") {
  const float edge[] = {0.0f, -0.0f, 1e-45f, 1.1754942e-38f, 1.17549435e-38f, 1.0f, -2.5f, 1.7014117e38f,
                        1.7014118e38f, 3.4028235e38f, -3.4028235e38f, INFINITY, -INFINITY};
  for (float x : edge) CHECK(bitsOf(twice(x)) == bitsOf(x + x));
  CHECK(isnan(twice(NAN)));
  uint32_t bits = 0x00000001UL;  // sweep the exponents and some mantissas, both signs
  for (int i = 0; i < 4000; ++i, bits = bits * 1664525UL + 1013904223UL) {
    float x;
    memcpy(&x, &bits, sizeof x);
    if (isnan(x)) continue;
    CHECK(bitsOf(twice(x)) == bitsOf(x + x));
  }
}
