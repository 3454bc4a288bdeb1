// Non-blocking, median-filtered Sharp GP2Y0A21YK0F reader on any AnalogInput (core/seams.h).
// The sensor makes one measurement every 38.3 +- 9.6 ms and holds its output in between, with
// spikes when its IR LED fires. Back-to-back reads (what most libraries do: 25 reads in ~3 ms)
// all see the same measurement, so their median only removes ADC noise. Here one raw sample is
// taken every samplePeriodUs (10 ms by default) and the median of the last N (5: 40 ms) spans a
// whole sensor period, which also removes a spike or a single bad measurement.
#ifndef ENCODERLESS_SENSE_SHARP_IR_H
#define ENCODERLESS_SENSE_SHARP_IR_H

#include <math.h>
#include <stdint.h>

#include "../core/ring_buffer.h"
#include "../core/stats.h"
#include "../core/status.h"
#include "../core/timing.h"
#include "sharp_ir_model.h"

namespace encoderless {

/// Analog: models AnalogInput (readRaw(), maxRaw(), referenceVolts()). N: raw samples in the
/// median (odd is best; N * samplePeriodUs should cover one 38 ms sensor period).
template <typename Analog, uint8_t N = 5>
class SharpIr {
  static_assert(N >= 1 && N <= 31, "SharpIr: median of 1..31 samples");

 public:
  /// Datasheet: output unstable until the first measurement (38.3 + 9.6 ms) plus 5 ms after power.
  static constexpr uint32_t kWarmUpUs = 53000;
  static constexpr uint32_t kDefaultSamplePeriodUs = 10000;

  constexpr explicit SharpIr(Analog& adc, const SharpIrModel& model = SharpIrModel()) : adc_(adc), model_(model) {}

  /// The model turning volts into cm (use your sensor's fit).
  void setModel(const SharpIrModel& model) {
    model_ = model;
    classify();
  }
  const SharpIrModel& model() const { return model_; }

  /// Time between raw samples, µs (> 0). Takes effect at the next sample.
  void setSamplePeriodUs(uint32_t periodUs) { periodUs_ = periodUs > 0 ? periodUs : 1; }
  uint32_t samplePeriodUs() const { return periodUs_; }

  /// Start (or restart) at nowUs: forgets all samples; the first is taken kWarmUpUs later, so a
  /// sensor powered up with the board gives no unstable first value. Blocks on nothing.
  void begin(uint32_t nowUs) {
    ring_.clear();
    status_ = Status::NoData;
    distanceCm_ = NAN;
    medianRaw_ = 0;
    spreadRaw_ = 0;
    nextUs_ = nowUs + kWarmUpUs;
    started_ = true;
  }

  /// Call often (every loop). Takes one raw sample when one is due and refreshes the filtered
  /// value; returns true when it did. Blocks only for one ADC conversion (~112 µs on AVR).
  bool update(uint32_t nowUs) {
    if (!started_) begin(nowUs);
    if (!reached(nowUs, nextUs_)) return false;
    // Keep the schedule (no drift) unless the caller fell more than a period behind.
    nextUs_ += periodUs_;
    if (reached(nowUs, nextUs_)) nextUs_ = nowUs + periodUs_;
    Sample s;
    s.tUs = nowUs;
    s.raw = adc_.readRaw();
    ring_.push(s);
    if (!ring_.full()) return true;  // status stays NoData until the window is full
    uint16_t raws[N];
    uint16_t lo = 0xFFFFu, hi = 0;
    for (uint8_t i = 0; i < N; ++i) {
      raws[i] = ring_[i].raw;
      if (raws[i] < lo) lo = raws[i];
      if (raws[i] > hi) hi = raws[i];
    }
    medianRaw_ = medianInPlace(raws, N);
    spreadRaw_ = uint16_t(hi - lo);
    // The median belongs to the middle of the window (wrap-safe: half the span past the oldest).
    timeUs_ = ring_.oldest().tUs + elapsedUs(ring_.newest().tUs, ring_.oldest().tUs) / 2u;
    classify();
    return true;
  }

  /// Ok, or why distanceCm() is not a measurement: NoData (window not yet full), OutOfRange,
  /// TooClose, SensorAbsent (see sharp_ir_model.h for what a single reading cannot tell).
  Status status() const { return status_; }
  /// Filtered distance, cm; a bound (maxCm or minCm) on OutOfRange/TooClose, NaN otherwise.
  float distanceCm() const { return distanceCm_; }
  /// Median of the window in ADC counts and in volts.
  uint16_t medianRaw() const { return medianRaw_; }
  float volts() const { return detail::sharpCountsToVolts(medianRaw_, adc_.maxRaw(), adc_.referenceVolts()); }
  /// Largest minus smallest raw count in the window: a few tens normally (GNBot logs: 12-20);
  /// hundreds hint at a floating (unplugged) input. 0 before the window is full.
  uint16_t spreadRaw() const { return spreadRaw_; }
  /// Time the filtered value stands for: the middle of its window, µs.
  uint32_t timeUs() const { return timeUs_; }
  /// True when the window is full and its newest sample is at most two sample periods old (the
  /// caller keeps calling update()).
  bool isFresh(uint32_t nowUs) const {
    return ring_.full() && elapsedUs(nowUs, ring_.newest().tUs) <= 2u * periodUs_;
  }

 private:
  struct Sample {
    uint32_t tUs;
    uint16_t raw;
  };

  void classify() {
    if (!ring_.full()) return;
    status_ = model_.rawToDistanceCm(medianRaw_, adc_.maxRaw(), adc_.referenceVolts(), distanceCm_);
  }

  Analog& adc_;
  SharpIrModel model_;
  RingBuffer<Sample, N> ring_;
  uint32_t periodUs_ = kDefaultSamplePeriodUs;
  uint32_t nextUs_ = 0;
  uint32_t timeUs_ = 0;
  float distanceCm_ = NAN;
  uint16_t medianRaw_ = 0;
  uint16_t spreadRaw_ = 0;
  Status status_ = Status::NoData;
  bool started_ = false;
};

// Out-of-class definitions so the constants may be bound to references before C++17.
template <typename Analog, uint8_t N>
constexpr uint32_t SharpIr<Analog, N>::kWarmUpUs;
template <typename Analog, uint8_t N>
constexpr uint32_t SharpIr<Analog, N>::kDefaultSamplePeriodUs;

}  // namespace encoderless

#endif  // ENCODERLESS_SENSE_SHARP_IR_H
