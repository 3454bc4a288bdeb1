// When the gyro's next FIFO sample arrives, in host time, learned from the driver's own looks at
// the FIFO count: a busy loop then looks once per sample, just after it arrives, instead of
// polling the count from an early guess on (each empty look is a bus transfer: ~3,200 cycles on
// an Uno with the real bus).
//
// What a look proves: one at host time t that finds the FIFO empty says the sample comes after t;
// one that finds it says it came by t + kFuzzUs (the count is read a little after the call's
// time, by a varying amount: interrupts, micros() steps of 4 us); a read that empties the FIFO
// says the sample after the last one read comes after t. The chip's samples are a period apart,
// so these bounds carry from sample to sample with the period's own bounds (estimate -+ slack).
// The period is measured over 1, 2, 4 ... 256 samples (a shift, not a division) from the bounds of
// both ends and taken when its error bound is smaller than the slack in use; every 256 samples it
// starts again, so a drifting clock is followed. Nothing known (start, FIFO reset, a bound proven
// wrong): slack 1/16 of the period, the chip's tolerance.
//
// Where to look: at the latest the sample can be (upper bound) once the bounds are within
// kSureUs, so no look finds the FIFO empty; else in the middle (halves the bounds either way);
// else, knowing nothing, from the lower bound on. Every 64 samples without an empty look, one look
// goes before the lower bound, to prove the bounds are not late (they would never be proven wrong
// otherwise): a find there proves them wrong if the look came a fuzz before the bound, else the
// next sample is checked again, earlier (a slow loop's calls come late). A sample that is not there
// at its upper bound is chased every call, as before.
//
// Times are kept in 16 bits of 1/2 us from the last look that read (a period of up to 12 ms is
// tracked: 84 Hz and up; a longer one waits 15/16 of it from the last proven lower bound, as the
// driver did before); a backlog (more than two samples at once, or samples left in the FIFO)
// starts again from that look: such a loop reads whatever came at every call anyway.
#ifndef ENCODERLESS_IMU_SAMPLE_CLOCK_H
#define ENCODERLESS_IMU_SAMPLE_CLOCK_H

#include <stdint.h>

#include "../core/numeric.h"

// Out of line, and not cloned for the one global driver on AVR: a clone addresses the members
// with 4-byte absolute loads, ~260 bytes more over the three functions.
#if defined(__AVR__)
#define ENCODERLESS_CLOCK_OUT_OF_LINE __attribute__((noinline, noclone))
#else
#define ENCODERLESS_CLOCK_OUT_OF_LINE
#endif

namespace encoderless {

class SampleClock {
 public:
  static const uint8_t kFuzzUs = 20;             ///< a look's time uncertainty (see above)
  static const uint8_t kSureUs = 64;             ///< bounds this close: look at the upper one
  static const uint8_t kCheckEverySamples = 64;  ///< samples without an empty look before a check

  /// Nothing known of the phase; period nominal (us, at most kMaxPeriodUs to be tracked), slack
  /// 1/16 of it. (After configuration.)
  void begin(uint32_t periodUs) {
    periodUs_ = periodUs;
    nominal_ = periodUs <= kMaxPeriodUs ? uint16_t(periodUs << 1) : 0;
    period_ = nominal_;
    forget();
  }

  /// The FIFO was empty at nowUs: a look found no sample (the caller looks again every call until
  /// one comes), or the FIFO was just reset (restart: nothing known of the phase).
  ENCODERLESS_CLOCK_OUT_OF_LINE void emptyAt(uint32_t nowUs, bool restart) {
    sinceEmpty_ = 0;
    stale_ = false;
    lowerUs_ = nowUs;
    const uint32_t d = nowUs - baseUs_;
    if (restart || d >= kMaxPeriodUs || uint16_t(d << 1) >= hi_) {  // not there at its latest: wrong
      forget();
      rebase(nowUs);
      return;
    }
    const uint16_t t = uint16_t(d << 1);
    if (t > lo_) lo_ = t;
    if (t > realLo_) realLo_ = t;
  }

  /// n >= 1 samples were read at nowUs; `drained`: the FIFO held no more (else the next is waiting).
  /// Returns the host time (us) of the next look (nowUs or earlier: look at once).
  ENCODERLESS_CLOCK_OUT_OF_LINE uint32_t read(uint32_t nowUs, uint16_t n, bool drained) {
    const uint32_t d = nowUs - baseUs_;
    if (nominal_ == 0) {
      // A period too long to track: no sample a period (less the chip's 1/16 tolerance) after the
      // latest this one can be known to have come after (an empty look, or the last wait's end).
      if (!drained) return nowUs;
      return lowerUs_ += periodUs_ - (periodUs_ >> 4);
    }
    if (!drained || stale_ || n > 2 || d >= kMaxPeriodUs) {
      // A backlog or a late call: start again from this look, which after a drain bounds the next
      // sample (it comes after the look, within a period of the newest read, which came by it). Not
      // so while samples are left: the next of them came before the look, so the next read starts
      // again too.
      stale_ = !drained;
      forget();
      rebase(nowUs);
      return nowUs;
    }
    const uint16_t t = uint16_t(d << 1), by = uint16_t(t + 2 * kFuzzUs);
    uint16_t lo = lo_, hi = hi_;
    if (n == 2) {  // bounds of the newest sample read: a period after the next unread one's
      lo = uint16_t(lo + min_);
      hi = uint16_t(hi + max_);
    }
    if (hi > by) hi = by;
    if (lo < realLo_) lo = realLo_;
    if (hi <= lo) {  // proven wrong (lo < arrival <= hi): keep what the looks show
      forget();
      lo = realLo_;
      hi = by;
    } else if (sinceEmpty_ >= kCheckEverySamples) {
      // The check found the sample but proved nothing: its look came too late after the time set
      // (a slow call). Check again next sample, earlier.
      checkMargin_ = checkMargin_ >= period_ >> 4 ? uint16_t(period_ >> 3) : uint16_t(checkMargin_ << 1);
    }
    span_ = uint16_t(span_ + n);
    if (!anchored_ || (span_ & (span_ - 1u)) == 0 || span_ >= 256) measure(lo, hi);
    if (sinceEmpty_ < 255) ++sinceEmpty_;
    // The next sample: a period later, and not before this look (it was not in the FIFO).
    lo = uint16_t(lo + min_ - t);
    hi = uint16_t(hi + max_ - t);
    if (int16_t(lo) < 0) lo = 0;
    rebase(nowUs);
    if (int16_t(hi) <= 0) {  // it should have come by now and has not: the bounds were wrong
      forget();
      hi = max_;
    }
    lo_ = lo;
    hi_ = hi;
    const uint16_t w = uint16_t(hi - lo);
    int16_t at;
    if (sinceEmpty_ >= kCheckEverySamples)
      at = int16_t(lo - 2 * kFuzzUs - checkMargin_);  // finds it only if the bounds are late
    else if (w <= 2 * kSureUs)
      at = int16_t(hi);
    else if (w <= period_ >> 1)
      at = int16_t(lo + (w >> 1));
    else
      at = int16_t(lo);
    return nowUs + uint32_t(int32_t((at + 1) >> 1));
  }

  /// Period estimate (us, 1/2 us resolution) and its slack, for tests and diagnostics.
  float periodUs() const { return float(period_) * 0.5f; }
  float slackUs() const { return float(max_ - period_) * 0.5f; }
  /// Bounds of the next sample's arrival relative to hostUs (us, may be negative).
  float earliestUs(uint32_t hostUs) const { return float(lo_) * 0.5f - float(int32_t(hostUs - baseUs_)); }
  float latestUs(uint32_t hostUs) const { return float(hi_) * 0.5f - float(int32_t(hostUs - baseUs_)); }

 private:
  // Periods up to this are tracked: the bounds of 1/2 us in 16 bits, relative to the last read,
  // then stay within +-16 ms in every sum below.
  static const uint16_t kMaxPeriodUs = 12000;

  // Times are relative to the last look that moved the base (1/2 us units).
  void rebase(uint32_t nowUs) {
    baseUs_ = nowUs;
    realLo_ = 0;
    lo_ = 0;
    hi_ = max_;
  }
  ENCODERLESS_AVR_NOINLINE void setSlack(uint16_t slack) {
    min_ = uint16_t(period_ - slack);
    max_ = uint16_t(period_ + slack);
  }
  ENCODERLESS_AVR_NOINLINE void forget() {
    setSlack(uint16_t(nominal_ >> 4));
    span_ = 0;
    anchored_ = false;
  }

  // The period from the bounds of this sample and of the anchor `span_` samples back (a power of
  // two: (sum - anchor) / (2 span) is a shift), taken when its error bound is below the slack in
  // use; then, every 256 samples, a new span.
  ENCODERLESS_CLOCK_OUT_OF_LINE void measure(uint16_t lo, uint16_t hi) {
    // lo + hi in 1/2 us from the anchor's base: 2 x the sample's mid time.
    const uint32_t sum = ((baseUs_ - anchorBaseUs_) << 2) + lo + hi;
    const uint16_t w = uint16_t(hi - lo);
    if (anchored_ && (span_ & (span_ - 1u)) == 0) {
      uint8_t shift = 1;
      for (uint16_t s = span_; s > 1; s = uint16_t(s >> 1)) ++shift;
      const uint16_t p = uint16_t((sum - anchorSum_) >> shift);
      // |error| <= (both widths) / (2 span), + 2 for its truncation, p's and a drifting clock.
      const uint16_t err = uint16_t(((uint32_t(w) + anchorW_) >> shift) + 2u);
      const uint16_t tol = uint16_t(nominal_ >> 4);
      if (uint16_t(p + tol - nominal_) <= 2 * tol && (err < uint16_t(max_ - period_) || span_ >= 256)) {
        period_ = p;
        setSlack(err < tol ? err : tol);
      }
    }
    if (!anchored_ || span_ >= 256) {  // a new span from here: a drifting clock is followed
      anchorBaseUs_ = baseUs_;
      anchorSum_ = uint32_t(lo) + hi;
      anchorW_ = w;
      span_ = 0;
      anchored_ = true;
    }
  }

  uint32_t baseUs_ = 0;          // host time the bounds below count from
  uint32_t periodUs_ = 5000;     // nominal
  uint32_t lowerUs_ = 0;         // a period too long to track: the last empty look or wait's end
  uint32_t anchorBaseUs_ = 0;    // ... and the period span's anchor
  uint32_t anchorSum_ = 0;       // the anchor's lo + hi from anchorBaseUs_
  uint16_t lo_ = 0, hi_ = 0;     // bounds of the next sample's arrival
  uint16_t realLo_ = 0;          // a lower bound from a look alone (last empty look or drain)
  uint16_t period_ = 10000, nominal_ = 10000;  // the period (estimate, nominal)
  uint16_t min_ = 9375, max_ = 10625;          // the period's bounds (estimate -+ slack)
  uint16_t anchorW_ = 0;                       // the anchor's hi - lo
  uint16_t checkMargin_ = 4 * kFuzzUs;         // how much earlier than needed a check looks
  uint16_t span_ = 0;                          // samples since the anchor
  uint8_t sinceEmpty_ = 0;                     // samples read since the last empty look
  bool anchored_ = false;
  bool stale_ = false;  // samples were left in the FIFO at the last read: the bounds are not theirs
};

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_SAMPLE_CLOCK_H
