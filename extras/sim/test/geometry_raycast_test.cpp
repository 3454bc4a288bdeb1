// Ray casting and distances used by the IR model and the wall collisions.
#include <doctest/doctest.h>

#include <cmath>

#include "geometry.h"

using namespace sim;

TEST_CASE("a ray meets a perpendicular wall at its distance, head on") {
  const std::vector<Segment> walls = {{{30, -10}, {30, 10}}};
  const RayHit h = castRay({5, 0}, 0, walls, 300);
  REQUIRE(h.hit);
  CHECK(h.distanceCm == doctest::Approx(25));
  CHECK(h.incidenceRad == doctest::Approx(0).epsilon(1e-12));
  CHECK(h.segment == 0);
}

TEST_CASE("a slanted ray reads the longer path and the incidence angle") {
  const std::vector<Segment> walls = {{{20, -100}, {20, 100}}};
  const RayHit h = castRay({0, 0}, degToRad(30), walls, 300);
  REQUIRE(h.hit);
  CHECK(h.distanceCm == doctest::Approx(20 / std::cos(degToRad(30))));
  CHECK(radToDeg(h.incidenceRad) == doctest::Approx(30));
}

TEST_CASE("the nearest of several walls wins; walls behind, beside or past the range are not seen") {
  const std::vector<Segment> walls = {
      {{50, -10}, {50, 10}},    // far
      {{20, -10}, {20, 10}},    // near
      {{-5, -10}, {-5, 10}},    // behind
      {{0, 5}, {100, 5}},       // parallel, beside
      {{10, 1}, {10, 20}},      // segment that ends above the ray
  };
  RayHit h = castRay({0, 0}, 0, walls, 300);
  REQUIRE(h.hit);
  CHECK(h.segment == 1);
  CHECK(h.distanceCm == doctest::Approx(20));
  h = castRay({0, 0}, 0, walls, 15);
  CHECK_FALSE(h.hit);
  h = castRay({0, 0}, kPi / 2, walls, 300);  // straight up: meets the parallel wall at y = 5
  REQUIRE(h.hit);
  CHECK(h.segment == 3);
  CHECK(h.distanceCm == doctest::Approx(5));
}

TEST_CASE("point to segment distance uses the end points beyond the segment") {
  const Segment s{{0, 0}, {10, 0}};
  CHECK(distanceToSegment({5, 3}, s) == doctest::Approx(3));
  CHECK(distanceToSegment({13, 4}, s) == doctest::Approx(5));
  CHECK(distanceToSegment({-3, -4}, s) == doctest::Approx(5));
}

TEST_CASE("wrapPi keeps angles in (-pi, pi]") {
  CHECK(wrapPi(3 * kPi) == doctest::Approx(kPi));
  CHECK(wrapPi(-kPi) == doctest::Approx(kPi));
  CHECK(wrapPi(-kPi / 2 - 4 * kPi) == doctest::Approx(-kPi / 2));
}
