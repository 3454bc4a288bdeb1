// The speed model's shape (calib/speed_run_fit.h): the staircase read between its steps and
// corrected for the settling its steps missed, the polyline through the shape's points, and the
// track constant pooled over runs. Synthetic data with a known truth.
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

// What the staircase measures: step k still lacks the fraction `lag` of its change from step k-1.
void staircase(double lag, uint16_t* r, uint8_t n) {
  for (uint8_t k = 0; k < n; ++k) {
    const double prev = k ? truth(k - 1) : 0.0;
    const double measured = truth(k) - lag * (truth(k) - prev);
    r[k] = uint16_t(lround(measured / double(kStairUnit)));
  }
}

}  // namespace

TEST_CASE("the staircase at and between its steps, corrected by the lag fraction, gives the true rate") {
  const uint8_t n = 12;
  for (double lag : {0.0, 0.15, 0.3}) {
    uint16_t r[n];
    staircase(lag, r, n);
    // The correction is first order: it leaves lag^2 times the response's bend from one step to
    // the next (largest where the wheel starts), plus the samples' rounding.
    double bend = 0.0;
    for (int k = 0; k < n; ++k) {
      auto t = [](int i) { return i < 0 ? 0.0 : truth(i); };
      bend = fmax(bend, fabs((t(k) - t(k - 1)) - (t(k - 1) - t(k - 2))));
    }
    double worstRaw = 0.0;
    for (double k = 0.0; k <= n - 1; k += 0.25) {
      float change = 0.0f;
      const float g = stairRateAt(r, n, float(k), -0.5f, &change);
      // between steps the truth is taken as the line between its steps
      const int i = int(k);
      const double f = k - i;
      const double want = i + 1 < n ? truth(i) + f * (truth(i + 1) - truth(i)) : truth(i);
      CAPTURE(lag);
      CAPTURE(k);
      CHECK(fabs(double(g) + lag * double(change) - want) <= 3e-4 + lag * lag * bend);
      worstRaw = fmax(worstRaw, fabs(double(g) - want));
    }
    // the uncorrected staircase is off by the lag times a step's change (~0.09 rad/s)
    if (lag > 0) CHECK(worstRaw > 0.5 * lag * 0.09);
  }
}

TEST_CASE("the staircase below its first step falls to zero where the line meets zero, and stays flat past its last") {
  uint16_t r[4] = {uint16_t(0.1f / kStairUnit), uint16_t(0.2f / kStairUnit), uint16_t(0.3f / kStairUnit),
                   uint16_t(0.35f / kStairUnit)};
  float change = 0.0f;
  CHECK(stairRateAt(r, 4, -1.0f, -2.0f, &change) == doctest::Approx(0.05).epsilon(1e-3));  // halfway to zero
  CHECK(change == doctest::Approx(0.05).epsilon(1e-3));                                      // from standing still
  CHECK(stairRateAt(r, 4, -3.0f, -2.0f, &change) == 0.0f);                                   // past the zero
  CHECK(stairRateAt(r, 4, 0.0f, 0.0f, &change) == 0.0f);                                     // no room below
  CHECK(stairRateAt(r, 4, 7.0f, -2.0f, &change) == doctest::Approx(0.35).epsilon(1e-3));
  CHECK(change == doctest::Approx(0.05).epsilon(1e-2));  // the last step's change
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
