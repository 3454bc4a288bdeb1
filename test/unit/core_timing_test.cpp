#include <doctest/doctest.h>

#include "encoderless/core/timing.h"

using namespace encoderless;

TEST_CASE("elapsedUs is correct across the micros() wrap") {
  CHECK(elapsedUs(0x00000100u, 0xFFFFFF00u) == 512u);
  CHECK(elapsedUs(0u, 0xFFFFFFFFu) == 1u);
  CHECK(elapsedUs(1000u, 400u) == 600u);
  CHECK(elapsedUs(5u, 5u) == 0u);
  static_assert(elapsedUs(0x00000100u, 0xFFFFFF00u) == 512u, "constexpr");
  // A 20 ms control period measured on both sides of the wrap.
  for (uint32_t then = 0xFFFF0000u; then != 0x00010000u; then += 0x1000u) CHECK(elapsedUs(then + 20000u, then) == 20000u);
}

TEST_CASE("elapsedS converts the wrap-safe difference to seconds") {
  CHECK(elapsedS(0x00000100u, 0xFFFFFF00u) == doctest::Approx(512e-6f).epsilon(1e-5).scale(0));
  CHECK(elapsedS(2500000u, 500000u) == doctest::Approx(2.0f));
}

TEST_CASE("reached() holds across the wrap") {
  const uint32_t deadline = 0x00000080u;  // just after the wrap
  CHECK_FALSE(reached(0xFFFFFF00u, deadline));
  CHECK_FALSE(reached(0x0000007Fu, deadline));
  CHECK(reached(0x00000080u, deadline));
  CHECK(reached(0x00001000u, deadline));
  // Deadline just before the wrap, now just after it.
  CHECK(reached(0x00000010u, 0xFFFFFFF0u));
  CHECK_FALSE(reached(0xFFFFFFE0u, 0xFFFFFFF0u));
  // Valid up to ~35 min either way.
  CHECK(reached(deadline + 0x7FFFFFFFu, deadline));
  CHECK_FALSE(reached(deadline - 1u, deadline));
}

TEST_CASE("secondsToUs rounds to whole microseconds") {
  CHECK(secondsToUs(0.0f) == 0u);
  CHECK(secondsToUs(1.5f) == 1500000u);
  CHECK(secondsToUs(0.0000014f) == 1u);
  CHECK(secondsToUs(0.02f) == 20000u);
}

TEST_CASE("Deadline expires after its duration, also across the wrap") {
  Deadline d;
  CHECK_FALSE(d.armed());
  CHECK_FALSE(d.expired(123u));  // not armed: never expired
  d.start(0xFFFFFF00u, 1000u);
  CHECK(d.armed());
  CHECK_FALSE(d.expired(0xFFFFFF00u));
  CHECK_FALSE(d.expired(0x000002E7u));  // 999 µs later
  CHECK(d.expired(0x000002E8u));        // 1000 µs later
  CHECK(d.elapsed(0x000002E8u) == 1000u);
  d.cancel();
  CHECK_FALSE(d.expired(0x00100000u));
}
