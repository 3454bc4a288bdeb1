// SampleClock, the driver's schedule of FIFO looks, in a simulated busy loop: a chip whose samples
// come a period apart (clock errors up to +-2 %, any phase), looks that read the count a varying
// time after the call and take a bus transfer's time, idle calls in between.
#include "doctest_el.h"

#include <math.h>
#include <stdint.h>

#include "encoderless/core/timing.h"
#include "encoderless/imu/sample_clock.h"

using encoderless::SampleClock;
using encoderless::reached;

namespace {

struct Lcg {
  uint32_t s;
  explicit Lcg(uint32_t seed) : s(seed) {}
  double next() {  // [0, 1)
    s = s * 1664525u + 1013904223u;
    return double(s >> 8) / 16777216.0;
  }
};

struct LoopResult {
  long samples = 0, emptyLooks = 0, looks = 0;
  double maxLateUs = 0, sumLateUs = 0;  // from a sample's arrival to the look that saw it
  long lateCount = 0;
};

// The chip: sample k arrives at t0 + k * period (host us). A look at call time t reads the count at
// t + 40..52 us (the code before the transfer, interrupts); an empty look takes 200 us, a read
// 400 us (Uno, 400 kHz bus with its overheads), an idle call 20..60 us. Only samples after
// `fromUs` are counted. `stopAfterUs`/`stopForUs`: the chip pauses once (samples come late).
LoopResult runLoop(SampleClock& c, double periodUs, double t0, double endUs, double fromUs, uint32_t seed,
                   double stopAtUs = -1, double stopForUs = 0) {
  LoopResult r;
  Lcg rng(seed);
  auto arrival = [&](long k) {
    const double a = t0 + double(k) * periodUs;
    return stopAtUs >= 0 && a >= stopAtUs ? a + stopForUs : a;
  };
  long read = 0;  // samples read so far (sample `read` is the next unread)
  double now = 0;
  c.begin(5000);
  c.emptyAt(0, true);  // FIFO reset at 0
  uint32_t look = 0;
  while (now < endUs) {
    const uint32_t nowUs = uint32_t(now);
    if (!reached(nowUs, look)) {
      now += 20 + 40 * rng.next();
      continue;
    }
    const double at = now + 40 + 12 * rng.next();
    long n = 0;
    while (arrival(read + n) <= at) ++n;
    const bool counted = now >= fromUs;
    if (counted) ++r.looks;
    if (n == 0) {
      c.emptyAt(nowUs, false);
      look = nowUs;
      if (counted) ++r.emptyLooks;
      now += 200;
      continue;
    }
    const double late = at - arrival(read);
    if (counted) {
      r.samples += n;
      r.sumLateUs += late;
      ++r.lateCount;
      if (late > r.maxLateUs) r.maxLateUs = late;
    }
    read += n;
    look = c.read(nowUs, uint16_t(n), true);
    now += 400;
  }
  return r;
}

}  // namespace

TEST_CASE("SampleClock: a busy loop looks about once per sample, right after it comes, at any clock error") {
  const double errors[] = {-0.02, -0.005, 0.0, 0.003, 0.02};
  uint32_t seed = 1;
  for (double e : errors) {
    for (int phase = 0; phase < 4; ++phase, ++seed) {
      SampleClock c;
      const double period = 5000.0 * (1.0 + e);
      const LoopResult r = runLoop(c, period, 700.0 + 1100.0 * phase, 12e6, 2e6, seed);
      CAPTURE(e);
      CAPTURE(phase);
      const double emptyPerSample = double(r.emptyLooks) / double(r.samples);
      // Learnt: the period within its slack, the slack a few of the half microseconds it is kept in
      // (it starts at 1/16 of the period, 312 us).
      CHECK(fabs(c.periodUs() - period) <= c.slackUs());
      CHECK(c.slackUs() <= 2.0f);
      // Polled from an early guess on, the old way, a look every ~250 us from 1/16 period early:
      // ~1.5-2.5 empty looks per sample. Here: an empty look only when the bounds are halved or
      // checked.
      CHECK(emptyPerSample < 0.1);
      CHECK(r.samples >= long(10e6 / period) - 1);
      CHECK(r.samples == r.lateCount);  // one sample per read: none waited a period in the FIFO
      // Seen by the first call after the bounds' end (within kSureUs + the fuzz + an idle call),
      // or, after a look that halved or checked them and found nothing, by the next look (an
      // empty look's 200 us later): never later than polling every call would. Soon on average.
      CHECK(r.maxLateUs <= 200 + 52 + 1);
      CHECK(r.sumLateUs / double(r.lateCount) < 60.0);
      if (phase == 0) MESSAGE("clock error " << e << ": " << emptyPerSample << " empty looks per sample, "
                              << r.sumLateUs / double(r.lateCount) << " us mean, " << r.maxLateUs << " us max from arrival to look");
    }
  }
}

TEST_CASE("SampleClock: a sample later than its bounds is chased every call and the bounds relearnt") {
  SampleClock c;
  // The chip stops for 3.7 ms once at 5 s (its samples after that come 3.7 ms later than due).
  const LoopResult r = runLoop(c, 5000.0, 900.0, 8e6, 4e6, 7, 5e6, 3700.0);
  // Found within one empty look's time (200 us) + the count's delay after it comes.
  CHECK(r.maxLateUs <= 200 + 52 + 1);
  CHECK(r.samples >= long(4e6 / 5000.0) - 2);
  CHECK(double(r.emptyLooks) / double(r.samples) < 0.2);
  CHECK(c.slackUs() <= 2.0f);
}

TEST_CASE("SampleClock: samples earlier than the bounds are caught by the periodic check") {
  SampleClock c;
  // Learn a 5000 us period, then the chip's samples come 600 us early (as if a clock jumped).
  const LoopResult r = runLoop(c, 5000.0, 1300.0, 8e6, 4e6, 11, 5e6, -600.0);
  // Until the check (every kCheckEverySamples samples without an empty look) finds a sample before
  // the lower bound, looks come up to ~600 us late; after, as before.
  CHECK(r.maxLateUs <= 600 + SampleClock::kSureUs + 60 + 52);
  SampleClock d;
  const LoopResult after = runLoop(d, 5000.0, 1300.0, 8e6, 5e6 + 5000.0 * 2 * SampleClock::kCheckEverySamples, 11, 5e6, -600.0);
  MESSAGE("early samples: " << r.maxLateUs << " us late at most; after the check " << after.maxLateUs);
  CHECK(after.maxLateUs <= 200 + 52 + 1);
  CHECK(double(after.emptyLooks) / double(after.samples) < 0.1);
}

TEST_CASE("SampleClock: a slow loop reads what came, and looks no later than every call") {
  // Calls every 7 ms (slower than the samples): every call that looks finds one or two samples.
  SampleClock c;
  c.begin(5000);
  c.emptyAt(0, true);
  long read = 0, maxBacklog = 0;
  for (uint32_t t = 3000; t < 2000000; t += 7000) {
    long n = 0;
    while (800.0 + 5000.0 * double(read + n) <= double(t) + 40) ++n;
    if (n > maxBacklog) maxBacklog = n;
    if (n == 0) {
      c.emptyAt(t, false);
      continue;
    }
    const uint32_t look = c.read(t, uint16_t(n), true);
    CHECK(reached(t + 7000, look));  // the next call looks
    read += n;
  }
  CHECK(maxBacklog <= 2);
  CHECK(read >= 399 - 1);
}

TEST_CASE("SampleClock: after a backlog read in parts, the bounds are learnt again, not kept late") {
  // A busy loop stalls for ~0.33 s (65-67 samples queue); the driver reads at most 64 per call, so
  // a read leaves 1-3 behind and the next call reads them. The samples after are read as before.
  for (uint32_t stallUs = 320000; stallUs <= 334000; stallUs += 1000) {
    SampleClock c;
    Lcg rng(5 + stallUs);
    const double t0 = 2300.0, period = 5000.0;
    long read = 0, lateAfter = 0;
    double now = 0, maxLate = 0;
    c.begin(5000);
    c.emptyAt(0, true);
    uint32_t look = 0;
    bool stalled = false;
    while (now < 6e6) {
      if (!stalled && now >= 3e6) {
        now += stallUs;
        stalled = true;
      }
      const uint32_t nowUs = uint32_t(now);
      if (!reached(nowUs, look)) {
        now += 20 + 40 * rng.next();
        continue;
      }
      const double at = now + 40 + 12 * rng.next();
      long n = 0;
      while (t0 + period * double(read + n) <= at) ++n;
      if (n == 0) {
        c.emptyAt(nowUs, false);
        look = nowUs;
        now += 200;
        continue;
      }
      const long take = n > 64 ? 64 : n;
      const double late = at - (t0 + period * double(read + take - 1));  // the newest taken
      if (stalled && take == n && now > 3.4e6) {
        if (late > maxLate) maxLate = late;
        ++lateAfter;
      }
      read += take;
      look = c.read(nowUs, uint16_t(take), take == n);
      now += 400;
    }
    CAPTURE(stallUs);
    CHECK(lateAfter > 400);
    CHECK(maxLate <= 200 + 52 + 1);
  }
}
