#include <doctest/doctest.h>
#include <math.h>
#include <stdint.h>

#include <random>
#include <vector>

#include "encoderless/core/line_fit.h"

using namespace encoderless;

// Purely relative comparison (doctest::Approx adds 1 to the scale, useless for small values).
inline doctest::Approx rel(double v, double eps) { return doctest::Approx(v).epsilon(eps).scale(0); }

namespace {
struct Ref {
  double slope, intercept, rms;
};
// Two-pass least squares in double, the reference.
Ref reference(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  Ref r;
  r.slope = sxy / sxx;
  r.intercept = my - r.slope * mx;
  double sse = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double e = y[i] - (r.intercept + r.slope * x[i]);
    sse += e * e;
  }
  r.rms = sqrt(sse / n);
  return r;
}
}  // namespace

TEST_CASE("exact line: slope, intercept, zero residual") {
  LineFit f;
  CHECK_FALSE(f.valid());
  for (int i = 0; i < 10; ++i) f.add(float(i), 3.0f + 2.0f * float(i));
  CHECK(f.valid());
  CHECK(f.count() == 10);
  CHECK(f.slope() == doctest::Approx(2.0f));
  CHECK(f.intercept() == doctest::Approx(3.0f));
  CHECK(f.predict(20.0f) == doctest::Approx(43.0f));
  CHECK(f.residualRms() < 1e-5f);
  CHECK(f.meanX() == doctest::Approx(4.5f));
  CHECK(f.meanY() == doctest::Approx(12.0f));
}

TEST_CASE("degenerate inputs") {
  LineFit f;
  f.add(1.0f, 5.0f);
  CHECK_FALSE(f.valid());
  CHECK(f.slope() == 0.0f);
  CHECK(f.predict(3.0f) == 5.0f);
  f.add(1.0f, 7.0f);  // same x: no slope
  CHECK_FALSE(f.valid());
  CHECK(f.predict(0.0f) == doctest::Approx(6.0f));
  f.add(1.0f, 9.0f);
  CHECK(f.residualRms() == doctest::Approx(sqrtf(8.0f / 3.0f)));  // spread about the mean
  f.add(3.0f, 10.0f);  // now defined: line through (1, 7) and (3, 10)
  CHECK(f.valid());
  CHECK(f.slope() == doctest::Approx(1.5f));
  CHECK(f.residualRms() == doctest::Approx(sqrtf(8.0f / 4.0f)));
  f.reset();
  CHECK(f.count() == 0);
  f.add(0.0f, 0.0f);
  f.add(2.0f, 1.0f);
  CHECK(f.slope() == doctest::Approx(0.5f));
  CHECK(f.residualRms() == 0.0f);
}

TEST_CASE("noisy line agrees with a double-precision two-pass fit") {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<double> xs, ys;
  LineFit f;
  for (int i = 0; i < 200; ++i) {
    const double x = -5.0 + 0.05 * i;
    const double y = 1.25 - 0.8 * x + noise(rng);
    xs.push_back(float(x));
    ys.push_back(float(y));
    f.add(float(x), float(y));
  }
  const Ref r = reference(xs, ys);
  CHECK(f.slope() == rel(r.slope, 1e-4));
  CHECK(f.intercept() == rel(r.intercept, 1e-4));
  CHECK(f.residualRms() == rel(r.rms, 1e-3));
  CHECK(f.residualRms() == rel(0.3, 0.15));  // the noise we put in
}

TEST_CASE("large offsets in float: micros() stamps near 4e9 against pulses near 1500") {
  // A slow ramp of a pulse width logged every 20 ms with a micros() stamp just before the wrap.
  // The stamps are floats (spacing 256 µs at 4e9), the shift by the first point keeps the fit.
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<double> xs, ys;
  LineFit f;
  const double t0 = 4.0e9, slopePerUs = 2.0e-5;  // 20 µs of pulse per second
  for (int i = 0; i < 500; ++i) {
    const float x = float(t0 + 20000.0 * i);
    const float y = float(1500.0 + slopePerUs * (double(x) - t0) + noise(rng));
    xs.push_back(x);
    ys.push_back(y);
    f.add(x, y);
  }
  const Ref r = reference(xs, ys);
  CHECK(f.slope() == rel(r.slope, 2e-3));
  CHECK(f.slope() == rel(slopePerUs, 0.02));
  CHECK(f.residualRms() == rel(r.rms, 5e-3));
  CHECK(f.predict(float(t0 + 5e6)) == rel(r.intercept + r.slope * double(float(t0 + 5e6)), 1e-5));

  // The naive normal equations in float on the same data are hopeless (that is why the shift).
  float sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    sx += float(xs[i]);
    sy += float(ys[i]);
    sxx += float(xs[i]) * float(xs[i]);
    sxy += float(xs[i]) * float(ys[i]);
  }
  const float n = float(xs.size());
  const float naive = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  CHECK_FALSE(fabsf(naive - float(r.slope)) <= 100.0f * fabsf(f.slope() - float(r.slope)));  // NaN counts as failed
}

TEST_CASE("x = pulse width near 1500 µs, y = rate: a servo's linear region") {
  LineFit f;
  std::vector<double> xs, ys;
  for (int p = 1550; p <= 1700; p += 5) {
    const double y = 0.012 * (p - 1540) + ((p / 5) % 3 - 1) * 0.01;
    xs.push_back(p);
    ys.push_back(float(y));
    f.add(float(p), float(y));
  }
  const Ref r = reference(xs, ys);
  CHECK(f.slope() == rel(r.slope, 1e-4));
  CHECK(f.intercept() == rel(r.intercept, 1e-3));
  // dead-band edge: where the line crosses zero
  CHECK(-f.intercept() / f.slope() == rel(-r.intercept / r.slope, 1e-4));
  CHECK(f.residualRms() == rel(r.rms, 1e-2));
}

TEST_CASE("tiny residual on a long steep line survives float (no cancellation)") {
  // IR distance (cm) against time (s) while driving: 40 -> 10 cm, noise 0.01 cm.
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> xs, ys;
  LineFit f;
  for (int i = 0; i < 1000; ++i) {
    const float x = float(0.003 * i);
    const float y = float(40.0 - 10.0 * x + noise(rng));
    xs.push_back(x);
    ys.push_back(y);
    f.add(x, y);
  }
  const Ref r = reference(xs, ys);
  CHECK(f.residualRms() == rel(r.rms, 0.05));
  CHECK(f.slope() == rel(-10.0, 1e-3));
}
