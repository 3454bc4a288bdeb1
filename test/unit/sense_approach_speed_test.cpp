// ApproachSpeed on synthetic distance streams: exact lines, noise, stamps near the micros() wrap,
// rejections (too few valid points, outliers) and the sliding window.
// Status has its own toString() (found by ADL, returns a C string) that doctest's unqualified
// call would pick and fail on; a qualified call prints statuses as their numbers (core/status.h).
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>
#include <math.h>

#include <cmath>
#include <initializer_list>

#include "encoderless/sense/approach_speed.h"

using namespace encoderless;

namespace {

/// Deterministic noise in [-1, 1] (a 32-bit LCG): the same stream on every machine.
struct Lcg {
  uint32_t s = 12345u;
  float next() {
    s = s * 1664525u + 1013904223u;
    return float(s >> 8) / float(1u << 23) - 1.0f;
  }
};

/// Feeds d(t) = d0 - speed * t every stepUs for durationUs, starting at stamp t0.
template <typename A, typename Noise>
void feed(A& a, uint32_t t0, uint32_t durationUs, float d0, float speedCmS, Noise noise,
          uint32_t stepUs = 10000) {
  for (uint32_t e = 0; e <= durationUs; e += stepUs)
    a.add(t0 + e, d0 - speedCmS * float(e) * 1e-6f + noise(), true);
}

}  // namespace

TEST_CASE("an exact line gives its slope, negative range rate while approaching") {
  ApproachSpeed<> a;
  feed(a, 0, 3000000, 45.0f, 5.0f, [] { return 0.0f; });
  REQUIRE(a.status() == Status::Ok);
  CHECK(a.approachSpeedCmPerS() == doctest::Approx(5.0f).epsilon(1e-3));
  CHECK(a.rangeRateCmPerS() == doctest::Approx(-5.0f).epsilon(1e-3));
  CHECK(a.residualRmsCm() < 0.01f);
  CHECK(a.worstResidualCm() < 0.01f);
  CHECK(a.validPoints() == 30);  // 100 ms bins over 0-3 s; the bin opened at 3.0 s is still open
  CHECK(a.spanS() == doctest::Approx(2.9f).epsilon(1e-3));
}

TEST_CASE("moving away gives a negative approach speed") {
  ApproachSpeed<> a;
  feed(a, 0, 2000000, 15.0f, -7.0f, [] { return 0.0f; });
  REQUIRE(a.status() == Status::Ok);
  CHECK(a.approachSpeedCmPerS() == doctest::Approx(-7.0f).epsilon(1e-3));
}

TEST_CASE("stamps near 2^32 and across the micros() wrap give the same estimate as small ones") {
  Lcg n1, n2;
  ApproachSpeed<> small, wrapped;
  feed(small, 1000, 3000000, 40.0f, 3.0f, [&] { return 0.3f * n1.next(); });
  feed(wrapped, 0xFFFFFFFFu - 1500000u, 3000000, 40.0f, 3.0f, [&] { return 0.3f * n2.next(); });
  REQUIRE(small.status() == Status::Ok);
  REQUIRE(wrapped.status() == Status::Ok);
  CHECK(wrapped.approachSpeedCmPerS() == doctest::Approx(small.approachSpeedCmPerS()).epsilon(1e-4));
  CHECK(wrapped.residualRmsCm() == doctest::Approx(small.residualRmsCm()).epsilon(1e-3));
}

TEST_CASE("noise: the error stays within a few standard errors, which shrink with the window") {
  Lcg n;
  // +-0.8 cm uniform (0.46 cm RMS), about the noise of a filtered Sharp reading at 30-40 cm.
  ApproachSpeed<> a;
  feed(a, 0, 3000000, 40.0f, 3.0f, [&] { return 0.8f * n.next(); });
  REQUIRE(a.status() == Status::Ok);
  const float err = fabsf(a.approachSpeedCmPerS() - 3.0f);
  MESSAGE("3 cm/s, 3 s window: estimate " << a.approachSpeedCmPerS() << " cm/s, std err "
                                          << a.slopeStdErrCmPerS() << " cm/s");
  CHECK(a.slopeStdErrCmPerS() > 0.0f);
  CHECK(a.slopeStdErrCmPerS() < 0.05f);
  CHECK(err < 4.0f * a.slopeStdErrCmPerS());
  // Binned means of 10 readings: residual RMS well below the raw 0.46 cm.
  CHECK(a.residualRmsCm() < 0.3f);

  ApproachSpeed<> shortWin;
  shortWin.setWindowUs(1000000);  // covers the last 0.5-1 s: 5-10 bins
  shortWin.setMinPoints(5);
  Lcg m;
  feed(shortWin, 0, 3000000, 40.0f, 3.0f, [&] { return 0.8f * m.next(); });
  REQUIRE(shortWin.status() == Status::Ok);
  CHECK(shortWin.slopeStdErrCmPerS() > 3.0f * a.slopeStdErrCmPerS());  // (3 s / 1 s)^1.5 = 5.2
}

TEST_CASE("too few valid readings: NotEnoughData, and no number") {
  ApproachSpeed<> a;
  feed(a, 0, 500000, 30.0f, 5.0f, [] { return 0.0f; });  // 5 bins < 8
  CHECK(a.status() == Status::NotEnoughData);
  CHECK(isnan(a.approachSpeedCmPerS()));
  // Invalid readings count as time passing, not as points.
  ApproachSpeed<> b;
  for (uint32_t e = 0; e <= 3000000; e += 10000) {
    const bool valid = (e / 100000u) % 5u == 0;  // one bin in five has valid readings
    b.add(e, valid ? 30.0f - 5.0f * float(e) * 1e-6f : 80.0f, valid);
  }
  CHECK(b.status() == Status::NotEnoughData);
  CHECK(b.validPoints() == 6);
  b.setMinPoints(5);
  b.add(3010000, 0.0f, false);  // anything that closes a bin re-evaluates
  b.add(3110000, 0.0f, false);
  CHECK(b.status() == Status::Ok);
  CHECK(b.approachSpeedCmPerS() == doctest::Approx(5.0f).epsilon(1e-3));
}

TEST_CASE("an outlier in the window rejects it, with the residual that says why") {
  ApproachSpeed<> a;
  for (uint32_t e = 0; e <= 3000000; e += 10000) {
    float d = 40.0f - 4.0f * float(e) * 1e-6f;
    if (e >= 1500000 && e < 1600000) d += 20.0f;  // 100 ms of something else in the beam
    a.add(e, d, true);
  }
  CHECK(a.status() == Status::Outliers);
  CHECK(isnan(a.approachSpeedCmPerS()));
  CHECK(a.worstResidualCm() > 10.0f);
  // Once the bad bin has left the 3 s window, the estimate is back.
  for (uint32_t e = 3010000; e <= 5000000; e += 10000) a.add(e, 40.0f - 4.0f * float(e) * 1e-6f, true);
  CHECK(a.status() == Status::Ok);
  CHECK(a.approachSpeedCmPerS() == doctest::Approx(4.0f).epsilon(1e-3));
  // A looser limit accepts the same window (and a biased slope).
  ApproachSpeed<> loose;
  loose.setResidualLimit(50.0f);
  for (uint32_t e = 0; e <= 3000000; e += 10000)
    loose.add(e, 40.0f - 4.0f * float(e) * 1e-6f + ((e >= 1500000 && e < 1600000) ? 20.0f : 0.0f), true);
  CHECK(loose.status() == Status::Ok);
}

TEST_CASE("the residual limit grows with distance like the Sharp's noise") {
  ApproachSpeed<> a;
  CHECK(a.residualLimitCm(0.0f) == doctest::Approx(2.0f));
  CHECK(a.residualLimitCm(30.0f) == doctest::Approx(4.0f));
  CHECK(a.residualLimitCm(40.0f) == doctest::Approx(2.0f * (1.0f + 16.0f / 9.0f)));
  // The same 3 cm jump is an outlier at 12 cm and noise-sized at 40 cm.
  for (float base : {12.0f, 40.0f}) {
    CAPTURE(base);
    ApproachSpeed<> b;
    for (uint32_t e = 0; e <= 3000000; e += 10000) {
      float d = base + 3.0f - 1.0f * float(e) * 1e-6f;  // 1 cm/s, ending at `base`
      if (e >= 2000000 && e < 2100000) d += 3.0f;
      b.add(e, d, true);
    }
    CHECK(b.status() == (base < 20.0f ? Status::Outliers : Status::Ok));
  }
}

TEST_CASE("a gap in the readings: old bins fall out of the window, reset forgets everything") {
  ApproachSpeed<> a;
  feed(a, 0, 3000000, 40.0f, 5.0f, [] { return 0.0f; });
  REQUIRE(a.status() == Status::Ok);
  // 10 s later a new run at another speed: the first bins of it are too few on their own.
  feed(a, 13000000, 400000, 40.0f, 2.0f, [] { return 0.0f; });
  CHECK(a.status() == Status::NotEnoughData);
  feed(a, 13410000, 2000000, 40.0f - 0.82f, 2.0f, [] { return 0.0f; });
  REQUIRE(a.status() == Status::Ok);
  CHECK(a.approachSpeedCmPerS() == doctest::Approx(2.0f).epsilon(1e-3));
  a.reset();
  CHECK(a.status() == Status::NotEnoughData);
  CHECK(a.validPoints() == 0);
}

TEST_CASE("the window: the estimate covers between half the window and all of it; N changes nothing") {
  ApproachSpeed<> a;
  ApproachSpeed<8> small;  // N no longer sizes a buffer: the same estimator
  a.setWindowUs(800000);
  small.setWindowUs(800000);
  a.setMinPoints(3);
  small.setMinPoints(3);
  float minSpan = 1e9f, maxSpan = 0.0f;
  for (uint32_t e = 0; e <= 5000000; e += 10000) {
    const float d = 40.0f - 5.0f * float(e) * 1e-6f;
    const bool closed = a.add(e, d, true);
    CHECK(small.add(e, d, true) == closed);
    if (!closed || e < 1000000) continue;
    REQUIRE(a.status() == Status::Ok);
    CHECK(a.approachSpeedCmPerS() == doctest::Approx(5.0f).epsilon(1e-3));
    CHECK(small.approachSpeedCmPerS() == a.approachSpeedCmPerS());
    CHECK(small.spanS() == a.spanS());
    minSpan = std::fmin(minSpan, a.spanS());
    maxSpan = std::fmax(maxSpan, a.spanS());
  }
  MESSAGE("0.8 s window, 100 ms bins: the fit spans " << minSpan << " to " << maxSpan << " s");
  CHECK(minSpan >= 0.4f - 0.001f);
  CHECK(maxSpan <= 0.8f + 0.001f);
  CHECK(maxSpan - minSpan > 0.25f);  // it does slide: old bins leave
}

TEST_CASE("stretch: readings admitted by time, not by value, so the noisy far edge does not bias") {
  // 50 runs at 5 cm/s from 45 to 5 cm with +-2 cm uniform noise: once with the stretch 12-38 cm,
  // once with the tempting per-reading rule "valid if 12 < d < 38" (which keeps, near each edge,
  // only the readings whose noise points inward, and flattens the line).
  double sumStretch = 0, sumCut = 0;
  const int runs = 50;
  for (int k = 0; k < runs; ++k) {
    Lcg n;
    n.s = 1000u + uint32_t(k);
    ApproachSpeed<64> stretch, cut;
    for (ApproachSpeed<64>* a : {&stretch, &cut}) {
      a->setWindowUs(10000000);
    }
    stretch.setStretch(12.0f, 38.0f, WallMotion::Toward);
    for (uint32_t e = 0; e <= 8000000; e += 10000) {
      const float d = 45.0f - 5.0f * float(e) * 1e-6f + 2.0f * n.next();
      stretch.add(e, d, true);
      cut.add(e, d, d > 12.0f && d < 38.0f);
    }
    REQUIRE(stretch.status() == Status::Ok);
    REQUIRE(cut.status() == Status::Ok);
    CHECK(stretch.stretchDone());
    sumStretch += stretch.approachSpeedCmPerS() - 5.0f;
    sumCut += cut.approachSpeedCmPerS() - 5.0f;
  }
  const double biasStretch = 100.0 * sumStretch / runs / 5.0, biasCut = 100.0 * sumCut / runs / 5.0;
  MESSAGE("mean error over " << runs << " runs: stretch " << biasStretch << " %, per-reading cut " << biasCut << " %");
  CHECK(std::fabs(biasStretch) < 0.5);
  CHECK(biasCut < -1.0);
}

TEST_CASE("stretch: the estimate freezes when the run leaves it; Away works the same way") {
  ApproachSpeed<64> a;
  a.setWindowUs(10000000);
  a.setStretch(12.0f, 38.0f, WallMotion::Away);
  CHECK_FALSE(a.inStretch());
  for (uint32_t e = 0; e <= 12000000; e += 10000) {
    a.add(e, 5.0f + 4.0f * float(e) * 1e-6f, true);  // 5 -> 53 cm at 4 cm/s
    if (e == 3000000) CHECK(a.inStretch());          // at 17 cm
  }
  CHECK(a.stretchDone());
  REQUIRE(a.status() == Status::Ok);
  CHECK(a.approachSpeedCmPerS() == doctest::Approx(-4.0f).epsilon(1e-3));
  // The window holds the stretch only: 12 to 38 cm is 6.5 s.
  CHECK(a.spanS() == doctest::Approx(6.4f).epsilon(0.02));
  CHECK_FALSE(a.add(12010000, 60.0f, true));  // frozen
  a.reset();
  CHECK_FALSE(a.stretchDone());
  CHECK(a.status() == Status::NotEnoughData);
}
