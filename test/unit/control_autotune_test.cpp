// Both auto-tuners on a toy yaw plant whose ultimate gain and period are known in closed form:
// heading = integral of the yaw rate, the rate follows the command through a dead time and a
// first-order lag and saturates at the servos' limit. Physics at 1 kHz, controller at 100 Hz (its
// zero-order hold adds half a sample of dead time to the analytic figures).
#include <doctest/doctest.h>
#include <math.h>

#include <deque>

#include "encoderless/control/relay_autotuner.h"
#include "encoderless/control/ultimate_gain_search.h"

using namespace encoderless;

namespace {

struct ToyYaw {
  double delayS, lagS, maxRateDps;
  double gain = 1.0;       // actual rate per commanded rate (-1: motor signs wrong)
  double noiseDeg = 0.0;   // uniform heading noise amplitude
  double heading = 0.0, rate = 0.0, t = 0.0;
  std::deque<double> queue;
  uint32_t seed = 12345u;

  ToyYaw(double delay, double lag, double maxRate) : delayS(delay), lagS(lag), maxRateDps(maxRate) {}
  void step1ms(double cmd) {
    queue.push_back(cmd);
    const size_t n = size_t(delayS * 1000.0 + 0.5);
    double d = 0.0;
    if (queue.size() > n) {
      d = queue.front();
      queue.pop_front();
    }
    d = fmax(-maxRateDps, fmin(maxRateDps, gain * d));
    rate += lagS > 0 ? (d - rate) * 0.001 / lagS : d - rate;
    heading += rate * 0.001;
    t += 0.001;
  }
  double measured() {
    seed = seed * 1664525u + 1013904223u;
    return heading + noiseDeg * (2.0 * (seed >> 8) / double(1u << 24) - 1.0);
  }
  // Ku, Tu of K e^{-s theta} / (s (1 + s tau)): phase -90 - atan(w tau) - w theta = -180.
  void analytic(double controlPeriodS, double* ku, double* tu) const {
    const double th = delayS + 0.5 * controlPeriodS;
    double lo = 0.1, hi = 1000.0;
    for (int i = 0; i < 200; ++i) {
      const double w = 0.5 * (lo + hi);
      (atan(w * lagS) + w * th > M_PI / 2 ? hi : lo) = w;
    }
    *tu = 2.0 * M_PI / lo;
    *ku = lo * sqrt(1.0 + lo * lagS * lo * lagS);
  }
};

// Run a tuner (anything with update(nowUs, heading) and isDone()) on the plant, controller every 10 ms.
template <class Tuner>
void run(Tuner& tuner, ToyYaw& p, double maxS = 200.0) {
  double cmd = 0.0;
  for (long k = 0; !tuner.isDone() && p.t < maxS; ++k) {
    if (k % 10 == 0) cmd = tuner.update(uint32_t(p.t * 1e6 + 0.5), float(p.measured()));
    p.step1ms(cmd);
  }
}

UltimateGainSearchConfig searchConfig() {
  UltimateGainSearchConfig c;
  c.maxRateDps = 130.0f;
  return c;
}

RelayAutotunerConfig relayConfig() {
  RelayAutotunerConfig c;
  c.relayRateDps = 65.0f;  // half the full rate, with the default band: 130 deg/s per deg
  return c;
}

}  // namespace

TEST_CASE("gain search finds the analytic Ku and Tu of the toy plant") {
  const double plants[][2] = {{0.05, 0.03}, {0.07, 0.02}, {0.02, 0.06}};
  for (const auto& pl : plants) {
    ToyYaw p(pl[0], pl[1], 130.0);
    double ku, tu;
    p.analytic(0.01, &ku, &tu);
    UltimateGainSearch s(searchConfig());
    REQUIRE(int(s.begin(0, 0.0f)) == int(Status::Busy));
    run(s, p);
    const TuningResult r = s.result(TuningRule::TyreusLuybenPid);
    CAPTURE(pl[0]);
    CAPTURE(pl[1]);
    REQUIRE(int(r.status) == int(Status::Ok));
    MESSAGE("search: Ku " << r.ultimateGain << " (analytic " << ku << "), Tu " << r.ultimatePeriodS << " s (" << tu
                          << "), " << int(r.trials) << " trials, " << r.durationS << " s");
    CHECK(fabs(r.ultimateGain / ku - 1.0) < 0.10);
    CHECK(fabs(r.ultimatePeriodS / tu - 1.0) < 0.10);
    CHECK(r.trials >= 4);
    CHECK(r.gains.kp == doctest::Approx(r.ultimateGain / 2.2f));
    CHECK(r.gains.ki == doctest::Approx(r.gains.kp / (2.2f * r.ultimatePeriodS)));
    CHECK(int(r.rule) == int(TuningRule::TyreusLuybenPid));
  }
}

TEST_CASE("relay tuner agrees with the analytic figures and is much faster") {
  const double plants[][2] = {{0.05, 0.03}, {0.07, 0.02}, {0.02, 0.06}};
  for (const auto& pl : plants) {
    ToyYaw p(pl[0], pl[1], 130.0), q(pl[0], pl[1], 130.0);
    double ku, tu;
    p.analytic(0.01, &ku, &tu);
    RelayAutotuner relay(relayConfig());
    REQUIRE(int(relay.begin(0, 0.0f)) == int(Status::Busy));
    run(relay, p);
    const TuningResult r = relay.result(TuningRule::ZieglerNicholsPid);
    CAPTURE(pl[0]);
    CAPTURE(pl[1]);
    REQUIRE(int(r.status) == int(Status::Ok));
    UltimateGainSearch s(searchConfig());
    s.begin(0, 0.0f);
    run(s, q);
    MESSAGE("relay: Ku " << r.ultimateGain << " (analytic " << ku << "), Tu " << r.ultimatePeriodS << " s (" << tu
                         << "), amplitude " << r.amplitudeDeg << " deg, " << r.durationS << " s vs search "
                         << s.result().durationS << " s");
    CHECK(fabs(r.ultimateGain / ku - 1.0) < 0.20);
    CHECK(fabs(r.ultimatePeriodS / tu - 1.0) < 0.15);
    CHECK(r.durationS < s.result().durationS / 3.0f);
    CHECK(r.trials == 4);
    CHECK(r.gains.kp == doctest::Approx(0.6f * r.ultimateGain));
  }
}

TEST_CASE("classic relay with hysteresis: 4d/(pi sqrt(a^2 - h^2)) on an integrator with dead time") {
  // For K e^{-s theta}/s the relay cycle has the ultimate period 4 theta and a triangular error
  // whose first harmonic gives Ku = pi / (2 theta) exactly (h = 0); h shifts it by asin(h/a).
  ToyYaw p(0.06, 0.0, 130.0);
  double ku, tu;
  p.analytic(0.01, &ku, &tu);
  RelayAutotunerConfig c = relayConfig();
  c.linearBandDeg = 0.0f;
  c.hysteresisDeg = 0.3f;
  RelayAutotuner relay(c);
  relay.begin(0, 0.0f);
  run(relay, p);
  const TuningResult r = relay.result();
  REQUIRE(int(r.status) == int(Status::Ok));
  MESSAGE("classic relay: Ku " << r.ultimateGain << " (analytic " << ku << "), Tu " << r.ultimatePeriodS << " s (" << tu
                               << ")");
  CHECK(fabs(r.ultimateGain / ku - 1.0) < 0.15);
  CHECK(fabs(r.ultimatePeriodS / tu - 1.0) < 0.15);
  // the peak amplitude instead of the first harmonic reads Ku about 8/pi^2 = 0.81 times lower
  RelayAutotunerConfig c2 = c;
  c2.useFundamental = false;
  ToyYaw q(0.06, 0.0, 130.0);
  RelayAutotuner peak(c2);
  peak.begin(0, 0.0f);
  run(peak, q);
  CHECK(peak.result().ultimateGain / r.ultimateGain == doctest::Approx(0.81).epsilon(0.05));
}

TEST_CASE("gain search copes with heading noise inside its noise band") {
  ToyYaw p(0.05, 0.03, 130.0);
  p.noiseDeg = 0.4;
  double ku, tu;
  p.analytic(0.01, &ku, &tu);
  UltimateGainSearch s(searchConfig());
  s.begin(0, 0.0f);
  run(s, p);
  const TuningResult r = s.result();
  REQUIRE(int(r.status) == int(Status::Ok));
  CHECK(fabs(r.ultimateGain / ku - 1.0) < 0.15);
  CHECK(fabs(r.ultimatePeriodS / tu - 1.0) < 0.15);
}

TEST_CASE("a first trial that does not oscillate ends in NoOscillation with zero gains, not NaN") {
  ToyYaw p(0.0, 0.0, 130.0);  // no dead time, no lag: a P loop at 100 Hz never sustains an oscillation
  UltimateGainSearch s(searchConfig());
  s.begin(0, 0.0f);
  run(s, p);
  const TuningResult r = s.result();
  CHECK(s.isDone());
  CHECK(int(r.status) == int(Status::NoOscillation));
  CHECK(r.trials == 1);
  CHECK(r.ultimateGain == 0.0f);
  CHECK(r.ultimatePeriodS == 0.0f);
  CHECK(r.gains.kp == 0.0f);
  CHECK(r.gains.ki == 0.0f);
  CHECK(r.gains.kd == 0.0f);
  CHECK(isFiniteF(r.gains.ki));
}

TEST_CASE("sustainRatio 0 judges a trial by its crossings alone (the thesis's rule); the default also wants no decay") {
  // A heading that oscillates about the trial's target with peaks shrinking by 0.8 per 0.2 s cycle:
  // after 2 s they are still ~2 deg, past the 1 deg noise band at every half-cycle.
  for (const float ratio : {0.9f, 0.0f}) {
    UltimateGainSearchConfig c = searchConfig();
    c.sustainRatio = ratio;
    UltimateGainSearch s(c);
    REQUIRE(int(s.begin(0, 0.0f)) == int(Status::Busy));
    const float target = s.targetDeg();
    for (uint32_t t = 0; t <= 2300000u && !s.isDone() && s.trials() == 1; t += 10000u) {
      const double ts = t * 1e-6;
      s.update(t, float(target - 20.0 * pow(0.8, ts / 0.2) * cos(2.0 * M_PI * ts / 0.2)));
    }
    CAPTURE(ratio);
    if (ratio > 0.0f) {
      CHECK(int(s.status()) == int(Status::NoOscillation));  // decaying: not sustained
    } else {
      CHECK(int(s.status()) == int(Status::Busy));  // sustained: the next, lower gain is tried
      CHECK(s.trials() == 2);
    }
  }
}

TEST_CASE("the search is bounded: trials, time, heading excursion") {
  {
    UltimateGainSearchConfig c = searchConfig();
    c.maxTrials = 3;
    ToyYaw p(0.05, 0.03, 130.0);
    UltimateGainSearch s(c);
    s.begin(0, 0.0f);
    run(s, p);
    CHECK(int(s.status()) == int(Status::Timeout));
    CHECK(s.trials() == 3);
    CHECK(s.result().gains.kp == 0.0f);
  }
  {
    UltimateGainSearchConfig c = searchConfig();
    c.timeoutS = 5.0f;
    ToyYaw p(0.05, 0.03, 130.0);
    UltimateGainSearch s(c);
    s.begin(0, 0.0f);
    run(s, p);
    CHECK(int(s.status()) == int(Status::Timeout));
    CHECK(p.t < 5.2);
  }
  {
    ToyYaw p(0.05, 0.03, 130.0);
    p.gain = -1.0;  // motors wired the wrong way round: the heading runs away
    UltimateGainSearch s(searchConfig());
    s.begin(0, 0.0f);
    run(s, p);
    CHECK(int(s.status()) == int(Status::OutOfRange));
    CHECK(fabs(p.heading) < 200.0);
    CHECK(s.update(uint32_t(p.t * 1e6), 0.0f) == 0.0f);  // done: commands stop
  }
}

TEST_CASE("gain search alternates +-45 deg targets around the start heading") {
  ToyYaw p(0.05, 0.03, 130.0);
  UltimateGainSearch s(searchConfig());
  s.begin(0, 10.0f);
  CHECK(s.targetDeg() == doctest::Approx(55.0f));
  CHECK(s.currentGain() == doctest::Approx(130.0f));  // full speed at 1 deg of error
  p.heading = 10.0;
  double minH = 1e9, maxH = -1e9, cmd = 0;
  for (long k = 0; p.t < 4.5; ++k) {
    if (k % 10 == 0) cmd = s.update(uint32_t(p.t * 1e6 + 0.5), float(p.heading));
    p.step1ms(cmd);
    minH = fmin(minH, p.heading);
    maxH = fmax(maxH, p.heading);
  }
  CHECK(s.trials() == 3);
  CHECK(maxH > 50.0);
  CHECK(minH > -60.0);
  CHECK(fabs(s.currentGain() - 130.0f / 1.5f / 1.5f) < 0.01f);
}

TEST_CASE("relay tuner: bad configuration, a stalled robot, abort") {
  RelayAutotuner bad;  // no relay amplitude
  CHECK(int(bad.begin(0, 0.0f)) == int(Status::InvalidArgument));
  CHECK(bad.isDone());
  CHECK(bad.update(1000, 0.0f) == 0.0f);

  RelayAutotunerConfig c = relayConfig();
  c.timeoutS = 3.0f;
  RelayAutotuner stalled(c);
  stalled.begin(0, 0.0f);
  ToyYaw p(0.05, 0.03, 130.0);
  p.gain = 0.0;  // wheels against a wall: no rotation at all
  run(stalled, p);
  CHECK(int(stalled.status()) == int(Status::NoOscillation));
  CHECK(stalled.result().gains.kp == 0.0f);

  RelayAutotuner r(relayConfig());
  r.begin(0, 0.0f);
  CHECK(r.update(0, 0.0f) == doctest::Approx(65.0f));  // kicks CCW first, at the full relay amplitude
  r.abort();
  CHECK(int(r.status()) == int(Status::Aborted));
  CHECK(r.update(10000, 0.0f) == 0.0f);
}

TEST_CASE("before begin() the tuners command nothing") {
  UltimateGainSearch s(searchConfig());
  CHECK(int(s.status()) == int(Status::NotStarted));
  CHECK(int(s.result().status) == int(Status::NotStarted));
  UltimateGainSearchConfig bad;
  UltimateGainSearch b(bad);
  CHECK(int(b.begin(0, 0.0f)) == int(Status::InvalidArgument));
  CHECK(b.update(100, 3.0f) == 0.0f);
}
