// The speed model's shape (calib/speed_run_fit.h): the staircase read between its steps and
// corrected for the settling its steps missed (from each step's own thirds), the polyline through
// the shape's points, and the track constant pooled over runs. Synthetic data with a known truth.
#include <doctest/doctest.h>
#include <math.h>
#include <stdint.h>

#include <initializer_list>

#include "encoderless/calib/speed_run_fit.h"

using namespace encoderless;

namespace {

// A servo-like response, rad/s against steps from the first moving one: a rounded foot, a
// straight part with a flat spot, a knee. Nothing about it is linear overall.
double truth(double k) {
  if (k < 0) return 0.0;
  double r = 0.09 * k + 0.03 * (1.0 - exp(-k));     // foot
  if (k > 6) r -= 0.04 * fmin(k - 6, 1.0);          // flat spot between steps 6 and 7
  if (k > 9) r -= 0.01 * (k - 9) * (k - 9);         // knee
  return r;
}

// What the staircase measures, step by step, for a wheel with a first-order lag tauMs: each step
// is held 60 ms, its command acts after its own delay (a servo frame, a late control step:
// latchMs(k), anything in [0, 25) ms), and its window's thirds [30, 40), [40, 50), [50, 60) ms
// are averaged. rate[] gets the window's mean, lack[] the thirds' m3 - m1 (kStairUnit); the
// thirds go into `settling`.
template <class Latch>
void staircase(double tauMs, Latch latchMs, uint16_t* rate, int16_t* lack, uint8_t n, StairSettling& settling) {
  const double dt = 0.01;  // ms
  double w = 0.0;          // the wheel, from standing still
  for (uint8_t k = 0; k < n; ++k) {
    const double d = latchMs(k);
    double third[3] = {0.0, 0.0, 0.0};
    for (int s = 0; s < 6000; ++s) {
      const double t = s * dt;
      const double target = t < d ? (k ? truth(k - 1) : 0.0) : truth(k);
      w = target + (w - target) * exp(-dt / tauMs);
      if (s >= 3000) third[(s - 3000) / 1000] += w * dt / 10.0;
    }
    settling.add(float(third[0]), float(third[1]), float(third[2]));
    rate[k] = uint16_t(lround((third[0] + third[1] + third[2]) / 3.0 / double(kStairUnit)));
    lack[k] = int16_t(lround((third[2] - third[0]) / double(kStairUnit)));
  }
}

}  // namespace

TEST_CASE("the staircase at and between its steps, corrected by the settling its steps' thirds show, gives the true rate") {
  const uint8_t n = 12;
  // Delays that differ from step to step (the commands drift against the servo's frames, and one
  // misses a frame), or one for all.
  auto drifting = [](uint8_t k) { return k == 7 ? 24.0 : 2.0 + 1.7 * k; };
  auto fixed = [](uint8_t) { return 10.0; };
  for (double tau : {12.0, 23.0, 40.0})
    for (int which = 0; which < 2; ++which) {
      uint16_t r[n];
      int16_t lack[n];
      StairSettling settling;
      if (which) staircase(tau, fixed, r, lack, n, settling);
      else staircase(tau, drifting, r, lack, n, settling);
      // the pooled factor is the one of this wheel's lag: rho = e^(-10 ms / tau)
      const double rho = exp(-10.0 / tau);
      CAPTURE(tau);
      CAPTURE(which);
      CHECK(settling.factor() == doctest::Approx((1 + rho + rho * rho) / (3 * (1 - rho * rho))).epsilon(0.01));
      double worstRaw = 0.0;
      for (double k = 0.0; k <= n - 1; k += 0.25) {
        float lackAt = 0.0f;
        const float g = stairRateAt(r, lack, n, float(k), -0.5f, &lackAt);
        // between steps the truth is taken as the line between its steps
        const int i = int(k);
        const double f = k - i;
        const double want = i + 1 < n ? truth(i) + f * (truth(i + 1) - truth(i)) : truth(i);
        CAPTURE(k);
        // left: the samples' rounding, and the factor's 1 % times the lack (up to ~0.06 rad/s)
        CHECK(fabs(double(g) + double(settling.factor()) * double(lackAt) - want) <= 1e-3);
        worstRaw = fmax(worstRaw, fabs(double(g) - want));
      }
      // uncorrected, a wheel as slow as the GNBot's (23 ms) lacks a good part of a step's change
      // (~0.09 rad/s); a 12 ms one less
      if (tau > 20.0) CHECK(worstRaw > 0.1 * 0.09);
    }
}

TEST_CASE("no settling seen: no correction; a wheel slower than the windows: the largest factor believed") {
  StairSettling none;
  CHECK(none.factor() == 0.0f);
  none.add(0.5f, 0.5f, 0.5f);
  CHECK(none.factor() == 0.0f);
  StairSettling slow;
  slow.add(0.50f, 0.60f, 0.70f);  // rho = 1
  const float r = StairSettling::kMaxRatio;
  CHECK(slow.factor() == doctest::Approx((1 + r + r * r) / (3 * (1 - r * r))));
  StairSettling fast;
  fast.add(0.50f, 0.60f, 0.60f);  // all of it in the first third: rho = 0
  CHECK(fast.factor() == doctest::Approx(1.0 / 3.0));
}

TEST_CASE("the staircase below its first step falls to zero where the line meets zero, and stays flat past its last") {
  uint16_t r[4] = {uint16_t(0.1f / kStairUnit), uint16_t(0.2f / kStairUnit), uint16_t(0.3f / kStairUnit),
                   uint16_t(0.35f / kStairUnit)};
  int16_t lack[4] = {int16_t(0.04f / kStairUnit), int16_t(0.02f / kStairUnit), int16_t(0.02f / kStairUnit),
                     int16_t(-0.01f / kStairUnit)};
  float lackAt = 0.0f;
  CHECK(stairRateAt(r, lack, 4, -1.0f, -2.0f, &lackAt) == doctest::Approx(0.05).epsilon(1e-3));  // halfway to zero
  CHECK(lackAt == doctest::Approx(0.02).epsilon(1e-3));                                             // and its lack
  CHECK(stairRateAt(r, lack, 4, -3.0f, -2.0f, &lackAt) == 0.0f);                                    // past the zero
  CHECK(lackAt == 0.0f);
  CHECK(stairRateAt(r, lack, 4, 0.0f, 0.0f, &lackAt) == 0.0f);  // no room below
  CHECK(stairRateAt(r, lack, 4, 0.5f, -2.0f, &lackAt) == doctest::Approx(0.15).epsilon(1e-3));
  CHECK(lackAt == doctest::Approx(0.03).epsilon(1e-3));
  CHECK(stairRateAt(r, lack, 4, 7.0f, -2.0f, &lackAt) == doctest::Approx(0.35).epsilon(1e-3));
  CHECK(lackAt == doctest::Approx(-0.01).epsilon(1e-2));  // the last step's (signed)
}

TEST_CASE("the shape's polyline runs through the origin and its points, and on past the last") {
  const SpeedPoint p[4] = {{0.25f, 0.3f}, {0.5f, 0.5f}, {0.75f, 0.8f}, {1.0f, 1.0f}};
  CHECK(shapeAt(p, 4, 0.125f) == doctest::Approx(0.15));
  CHECK(shapeAt(p, 4, 0.25f) == doctest::Approx(0.3));
  CHECK(shapeAt(p, 4, 0.625f) == doctest::Approx(0.65));
  CHECK(shapeAt(p, 4, 1.0f) == doctest::Approx(1.0));
  CHECK(shapeAt(p, 4, 1.2f) == doctest::Approx(1.16));
  CHECK(shapeAt(p, 1, 2.0f) == doctest::Approx(2.4));  // one point: a line through the origin
}

TEST_CASE("one track constant from runs: exact for runs that agree, each weighted by 1/rate") {
  TrackConstant k;
  CHECK(!(k.value() == k.value()));  // NaN before any run
  for (float g : {0.35f, 0.65f, 1.0f}) k.add(9.0f * g, g);
  CHECK(k.value() == doctest::Approx(9.0));
  // Two runs that disagree: the slow one (less scatter) counts four times as much.
  TrackConstant d;
  d.add(10.0f * 0.25f, 0.25f);
  d.add(12.0f * 1.0f, 1.0f);
  CHECK(d.value() == doctest::Approx((4.0 * 10.0 + 1.0 * 12.0) / 5.0));
}
