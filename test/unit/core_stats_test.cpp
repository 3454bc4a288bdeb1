#include <doctest/doctest.h>
#include <math.h>
#include <stdint.h>

#include <algorithm>
#include <random>
#include <vector>

#include "encoderless/core/stats.h"

using namespace encoderless;

// Purely relative comparison (doctest::Approx adds 1 to the scale, useless for small values).
inline doctest::Approx rel(double v, double eps) { return doctest::Approx(v).epsilon(eps).scale(0); }

namespace {
void twoPass(const std::vector<float>& v, double& mean, double& var) {
  double s = 0;
  for (float x : v) s += x;
  mean = s / double(v.size());
  double ss = 0;
  for (float x : v) ss += (x - mean) * (x - mean);
  var = v.size() > 1 ? ss / double(v.size() - 1) : 0.0;
}
}  // namespace

TEST_CASE("running stats: empty and single sample") {
  RunningStats s;
  CHECK(s.count() == 0);
  CHECK(s.variance() == 0.0f);
  s.add(3.5f);
  CHECK(s.count() == 1);
  CHECK(s.mean() == 3.5f);
  CHECK(s.variance() == 0.0f);
  s.add(5.5f);
  CHECK(s.mean() == doctest::Approx(4.5f));
  CHECK(s.variance() == doctest::Approx(2.0f));  // sample variance
  CHECK(s.stddev() == doctest::Approx(1.41421356f));
  s.reset();
  CHECK(s.count() == 0);
  CHECK(s.mean() == 0.0f);
}

TEST_CASE("Welford agrees with a two-pass computation, also with a large offset") {
  std::mt19937 rng(7);
  struct Case {
    float offset, sigma;
    int n;
  } cases[] = {{0.0f, 1.0f, 100}, {1500.0f, 2.0f, 1000}, {-40.0f, 0.01f, 5000}, {20.0f, 0.05f, 20000}};
  for (const Case& c : cases) {
    std::normal_distribution<float> d(c.offset, c.sigma);
    std::vector<float> v;
    RunningStats s;
    for (int i = 0; i < c.n; ++i) {
      v.push_back(d(rng));
      s.add(v.back());
    }
    double m, var;
    twoPass(v, m, var);
    CHECK(s.count() == uint32_t(c.n));
    CHECK(s.mean() == rel(m, 1e-5));
    CHECK(s.variance() == rel(var, 2e-3));
  }
}

TEST_CASE("Welford keeps a small spread on a gyro-bias-like offset where the naive formula fails") {
  // 10000 samples of 2000 +- 0.01: naive sum-of-squares in float loses everything.
  RunningStats s;
  float sum = 0, sumSq = 0;
  std::vector<float> v;
  for (int i = 0; i < 10000; ++i) {
    const float x = 2000.0f + ((i % 2) ? 0.01f : -0.01f);
    v.push_back(x);
    s.add(x);
    sum += x;
    sumSq += x * x;
  }
  double m, var;
  twoPass(v, m, var);
  CHECK(s.variance() == rel(var, 0.05));
  const float naive = (sumSq - sum * sum / 10000.0f) / 9999.0f;
  CHECK(fabsf(naive - float(var)) > 10.0f * fabsf(s.variance() - float(var)));
}

TEST_CASE("median of odd and even counts") {
  float odd[] = {5.0f, 1.0f, 4.0f, 2.0f, 3.0f};
  CHECK(medianInPlace(odd, 5) == 3.0f);
  for (int i = 0; i < 5; ++i) CHECK(odd[i] == float(i + 1));  // sorted in place
  float even[] = {10.0f, 40.0f, 20.0f, 30.0f};
  CHECK(medianInPlace(even, 4) == 25.0f);
  float one[] = {7.0f};
  CHECK(medianInPlace(one, 1) == 7.0f);
  CHECK(medianInPlace(one, 0) == 0.0f);
  int ints[] = {3, 9, -2, 4};
  CHECK(medianInPlace(ints, 4) == 3);  // (3 + 4) / 2 toward the lower
  int negs[] = {-3, -2};
  CHECK(medianInPlace(negs, 2) == -3);
}

TEST_CASE("median rejects a spike and leaves the source untouched") {
  const uint16_t raw[] = {512, 514, 1023, 511, 513};
  CHECK(medianOf<5>(raw, 5) == 513);
  CHECK(raw[2] == 1023);
  CHECK(medianOf<8>(raw, 4) == 513);  // {511,512,514,1023} -> (512+514)/2
  CHECK(medianOf<3>(raw, 5) == 514);  // cut to the first three: {512,514,1023}
}

TEST_CASE("median of large uint16_t values does not overflow") {
  const uint16_t v[] = {65000, 65534};
  CHECK(medianOf<2>(v, 2) == 65267);
  const uint8_t b[] = {250, 254};
  CHECK(medianOf<2>(b, 2) == 252);
}

TEST_CASE("median matches a sort for random inputs") {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> d(-1000, 1000);
  for (int trial = 0; trial < 200; ++trial) {
    const uint8_t n = uint8_t(1 + trial % 15);
    std::vector<int> v(n);
    for (int& x : v) x = d(rng);
    std::vector<int> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const int expect = (n & 1) ? sorted[n / 2] : sorted[n / 2 - 1] + (sorted[n / 2] - sorted[n / 2 - 1]) / 2;
    CHECK(medianInPlace(v.data(), n) == expect);
  }
}
