// The sweep fit on the real GNBot response sweeps (extras/data/gnbot, CC BY-SA 4.0, see its
// README.md). The "dead band of the data" is defined here independently of the fit: the noise level
// is the RMS rate over 1455-1490 µs (well inside the 1435-1507 µs band reported for these servos),
// the threshold is max(10 x that RMS, 0.01 rad/s), and the band runs from 1470 µs outward over every
// pulse whose |rate| stays at or below the threshold. The data's rate at a pulse is the mean of the
// samples within +-6 µs of it (the sweeps step 3 µs).
#include <doctest/doctest.h>
#include <math.h>

#include <initializer_list>

#include <string>
#include <vector>

#include "encoderless/motor/sweep_fit.h"
#include "support/csv_table.h"

using namespace encoderless;

namespace {

struct Sweep {
  std::vector<uint16_t> pulse;
  std::vector<float> rate;
};

Sweep load(const std::string& file, const std::string& motor) {
  testsupport::CsvTable t(std::string(EL_DATA_DIR) + "/gnbot/" + file);
  REQUIRE(t.ok());
  const int cm = t.column("motor"), cp = t.column("pulse_us"), cr = t.column("yaw_rate_rad_s");
  REQUIRE(cm >= 0);
  REQUIRE(cp >= 0);
  REQUIRE(cr >= 0);
  Sweep s;
  for (size_t i = 0; i < t.rows(); ++i) {
    if (t.text(i, cm) != motor) continue;
    s.pulse.push_back(uint16_t(t.number(i, cp)));
    s.rate.push_back(float(t.number(i, cr)));
  }
  REQUIRE(s.pulse.size() > 100);
  return s;
}

float dataRateAt(const Sweep& s, float pulseUs) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < s.pulse.size(); ++i)
    if (fabs(s.pulse[i] - pulseUs) <= 6.0) {
      sum += s.rate[i];
      ++n;
    }
  REQUIRE(n >= 3);
  return float(sum / n);
}

void dataDeadBand(const Sweep& s, uint16_t* lo, uint16_t* hi) {
  double ss = 0;
  int n = 0;
  size_t mid = 0;
  for (size_t i = 0; i < s.pulse.size(); ++i) {
    if (s.pulse[i] >= 1455 && s.pulse[i] <= 1490) {
      ss += double(s.rate[i]) * s.rate[i];
      ++n;
    }
    if (s.pulse[i] <= 1470) mid = i;
  }
  REQUIRE(n >= 5);
  const double thr = fmax(10.0 * sqrt(ss / n), 0.01);
  size_t a = mid, b = mid;
  while (a > 0 && fabs(s.rate[a - 1]) <= thr) --a;
  while (b + 1 < s.pulse.size() && fabs(s.rate[b + 1]) <= thr) ++b;
  *lo = s.pulse[a];
  *hi = s.pulse[b];
}

void checkSweep(const std::string& file, const std::string& motor) {
  CAPTURE(file);
  CAPTURE(motor);
  const Sweep s = load(file, motor);
  const SweepFitResult r = fitSweep(s.pulse.data(), s.rate.data(), uint16_t(s.pulse.size()));
  REQUIRE(int(r.status) == int(Status::Ok));
  REQUIRE(r.map.valid());

  uint16_t lo = 0, hi = 0;
  dataDeadBand(s, &lo, &hi);
  CHECK(abs(int(r.deadBandLowUs) - int(lo)) <= 10);
  CHECK(abs(int(r.deadBandHighUs) - int(hi)) <= 10);
  // The lines' zero crossings (what the map actually uses) lie inside the band, near its edges: the
  // response's foot is rounded, so the straight line meets zero a little inside the band.
  const float zLow = r.map.sign() < 0 ? r.map.positive().zeroPulseUs : r.map.negative().zeroPulseUs;
  const float zHigh = r.map.sign() < 0 ? r.map.negative().zeroPulseUs : r.map.positive().zeroPulseUs;
  CHECK(zLow >= lo - 3.0f);
  CHECK(zHigh <= hi + 3.0f);
  CHECK(fabs(zLow - lo) <= 15.0f);
  CHECK(fabs(zHigh - hi) <= 15.0f);

  for (float p : {1300.0f, 1650.0f}) {
    CAPTURE(p);
    bool sat = true;
    const float predicted = r.map.rateAt(p, &sat);
    const float measured = dataRateAt(s, p);
    CHECK_FALSE(sat);  // 1300 and 1650 lie inside the fitted linear regions
    CHECK(fabs(predicted / measured - 1.0f) < 0.05f);
    MESSAGE(file << " " << motor << ": band data " << lo << "-" << hi << " fit " << r.deadBandLowUs << "-"
                 << r.deadBandHighUs << " (line zeros " << zLow << ", " << zHigh << "), rate at " << p
                 << " us: fit " << predicted << " data " << measured << " (" << 100.0f * (predicted / measured - 1.0f)
                 << " %), linear to " << r.map.positive().topPulseUs << "/" << r.map.negative().topPulseUs
                 << " us, residual " << r.residualLowRadS << "/" << r.residualHighRadS << " rad/s");
  }
  // Sanity of the shape: in the files' sign convention pulses below the band give positive rates;
  // linear rates of 1.2-1.5 rad/s at the top of the region; residuals at the gyro-noise level.
  CHECK(r.map.sign() == -1);
  CHECK(r.map.maxPositiveRadS() > 1.0f);
  CHECK(r.map.maxNegativeRadS() < -1.0f);
  CHECK(r.residualLowRadS < 0.06f);
  CHECK(r.residualHighRadS < 0.06f);
}

}  // namespace

TEST_CASE("sweep fit on the real sweep with equal wheels") {
  checkSweep("motor_sweep_same_wheels.csv", "left");
  checkSweep("motor_sweep_same_wheels.csv", "right");
}

TEST_CASE("sweep fit on the real sweep with a bigger left wheel") {
  checkSweep("motor_sweep_bigger_left_wheel.csv", "left");
  checkSweep("motor_sweep_bigger_left_wheel.csv", "right");
}

TEST_CASE("the thesis's two-point fit on the same data lands near the sweep fit") {
  const Sweep s = load("motor_sweep_same_wheels.csv", "left");
  // Thesis step B: from 1472 µs walk outward until |rate| >= 0.15 rad/s; step C: the rate at 1300 µs.
  size_t i = 0;
  while (i + 1 < s.pulse.size() && s.pulse[i + 1] <= 1472) ++i;
  size_t e = i;
  while (e > 0 && fabs(s.rate[e]) < 0.15f) --e;
  const ServoDirection d = ServoMap::lineThrough(s.pulse[e], s.rate[e], 1300.0f, dataRateAt(s, 1300.0f));
  REQUIRE(d.valid());
  const SweepFitResult r = fitSweep(s.pulse.data(), s.rate.data(), uint16_t(s.pulse.size()));
  REQUIRE(int(r.status) == int(Status::Ok));
  CHECK(fabs(d.zeroPulseUs - r.map.positive().zeroPulseUs) < 10.0f);
  CHECK(fabs(d.slopeRadSPerUs() / r.map.positive().slopeRadSPerUs() - 1.0f) < 0.1f);
}

TEST_CASE("sweep fit refuses data it cannot use") {
  std::vector<uint16_t> p;
  std::vector<float> w;
  for (int i = 0; i < 100; ++i) {
    p.push_back(uint16_t(1000 + 10 * i));
    w.push_back(0.0f);
  }
  CHECK(int(fitSweep(p.data(), w.data(), 10).status) == int(Status::InvalidArgument));    // too short
  CHECK(int(fitSweep(p.data(), w.data(), 100).status) == int(Status::NoMotion));          // nothing moved
  for (int i = 0; i < 100; ++i) w[size_t(i)] = i < 40 ? 1.5f - 0.04f * float(i) : (i < 60 ? 0.0f : -0.04f * float(i - 59));
  p[50] = 900;                                                                   // not sorted
  CHECK(int(fitSweep(p.data(), w.data(), 100).status) == int(Status::InvalidArgument));
  p[50] = 1500;
  const SweepFitResult ok = fitSweep(p.data(), w.data(), 100);
  CHECK(int(ok.status) == int(Status::Ok));
  // one side never moves: the sweep stops before the band ends
  for (int i = 60; i < 100; ++i) w[size_t(i)] = 0.0f;
  CHECK(int(fitSweep(p.data(), w.data(), 100).status) != int(Status::Ok));
}
