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

#include "../core/numeric.h"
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

  constexpr explicit SharpIr(Analog& adc, const SharpIrModel& model = SharpIrModel())
      : adc_(adc), model_(model), raw_{}, nextUs_(0), periodUs_(kDefaultSamplePeriodUs), q_(kNotStarted) {}

  /// The model turning volts into cm (use your sensor's fit).
  void setModel(const SharpIrModel& model) {
    model_ = model;
    if (full()) classify();
  }
  const SharpIrModel& model() const { return model_; }

  /// Time between raw samples, µs (1..65535). Takes effect at the next sample.
  void setSamplePeriodUs(uint32_t periodUs) {
    periodUs_ = uint16_t(periodUs == 0 ? 1u : periodUs > 0xFFFFu ? 0xFFFFu : periodUs);
  }
  uint32_t samplePeriodUs() const { return periodUs_; }

  /// Start (or restart) at nowUs: forgets all samples; the first is taken kWarmUpUs later, so a
  /// sensor powered up with the board gives no unstable first value. Blocks on nothing.
  void begin(uint32_t nowUs) {
    q_ = kFilling;
    nextUs_ = nowUs + kWarmUpUs;
  }

  /// Call often (every loop). Takes one raw sample when one is due and refreshes the filtered
  /// value; returns true when it did. Blocks only for one ADC conversion (~112 µs on AVR).
  bool update(uint32_t nowUs) {
    if (q_ == kNotStarted) begin(nowUs);
    if (!reached(nowUs, nextUs_)) return false;
    // Keep the schedule (no drift) unless the caller fell more than a period behind.
    nextUs_ += periodUs_;
    if (reached(nowUs, nextUs_)) nextUs_ = nowUs + periodUs_;
    for (uint8_t i = N - 1; i > 0; --i) raw_[i] = raw_[i - 1];  // newest first
    raw_[0] = adc_.readRaw();
    if (!full()) {  // status stays NoData until the window is full
      if (++q_ != kFilling + N) return true;
      q_ = 0;  // full: any reading code
    }
    classify();
    return true;
  }

  /// Ok, or why distanceCm() is not a measurement: NoData (window not yet full), OutOfRange,
  /// TooClose, SensorAbsent (see sharp_ir_model.h for what a single reading cannot tell).
  ENCODERLESS_AVR_NOINLINE Status status() const {
    if (!full()) return Status::NoData;
    if (q_ == kAbsent) return Status::SensorAbsent;
    if (q_ > model_.maxQ_) return Status::OutOfRange;
    if (q_ < model_.minQ_) return Status::TooClose;
    return Status::Ok;
  }
  /// Filtered distance, cm (to 1/256 cm); a bound (maxCm or minCm) on OutOfRange/TooClose, NaN
  /// otherwise.
  ENCODERLESS_AVR_NOINLINE float distanceCm() const {
    if (!full() || q_ == kAbsent) return NAN;
    const uint16_t q = q_ > model_.maxQ_ ? model_.maxQ_ : q_ < model_.minQ_ ? model_.minQ_ : q_;
    return float(q) * (1.0f / 256.0f);
  }
  /// Median of the window in ADC counts (0 before the window is full) and in volts.
  uint16_t medianRaw() const {
    uint16_t s[N];
    return sorted(s);
  }
  float volts() const { return detail::sharpCountsToVolts(medianRaw(), adc_.maxRaw(), adc_.referenceVolts()); }
  /// The sample update() took last, in volts, unfiltered. For averaging over many of the sensor's
  /// own cycles (a calibration point): one count is ~5 mV and the sensor's noise ~30 mV, so a mean
  /// over several cycles resolves what a median of counts cannot.
  float newestVolts() const { return detail::sharpCountsToVolts(raw_[0], adc_.maxRaw(), adc_.referenceVolts()); }
  /// Largest minus smallest raw count in the window: a few tens normally (GNBot logs: 12-20);
  /// hundreds hint at a floating (unplugged) input. 0 before the window is full.
  uint16_t spreadRaw() const {
    uint16_t s[N];
    sorted(s);
    return full() ? uint16_t(s[N - 1] - s[0]) : 0;
  }
  /// Time the filtered value stands for: the middle of its window, µs (from the sample schedule:
  /// exact while update() is called at least once a period).
  uint32_t timeUs() const { return newestUs() - uint32_t(N - 1) * periodUs_ / 2u; }
  /// True when the window is full and its newest sample is at most two sample periods old (the
  /// caller keeps calling update()).
  bool isFresh(uint32_t nowUs) const {
    return full() && elapsedUs(nowUs, newestUs()) <= 2u * uint32_t(periodUs_);
  }

 private:
  // The filtered reading is one 16-bit word (RAM is tight on an Uno): with a full window, the
  // distance in the model's 1/256 cm, one step past the range's end when outside it (the model
  // keeps its range within 1..detail::kSharpCmQMax), or kAbsent; before that a state code.
  static constexpr uint16_t kAbsent = 0xFFFFu;
  static constexpr uint16_t kNotStarted = 0xFFFEu;
  static constexpr uint16_t kFilling = 0xFFC0u;  // + samples in the window so far (< N)
  static_assert(detail::kSharpCmQMax + 1u < kFilling, "SharpIr: range codes below the state codes");

  bool full() const { return q_ < kFilling || q_ == kAbsent; }

  /// The last sample was taken when the schedule was one period behind where it is now.
  uint32_t newestUs() const { return nextUs_ - periodUs_; }

  /// Copies the window into s sorted (ascending) and returns its median; 0 (s untouched) while
  /// the window is not full.
  uint16_t sorted(uint16_t* s) const {
    if (!full()) return 0;
    for (uint8_t i = 0; i < N; ++i) s[i] = raw_[i];
    return medianInPlace(s, N);
  }

  /// The model's answer for the median of the full window (as SharpIrModel::rawToDistanceCm),
  /// kept as q_.
  void classify() {
    const uint16_t raw = medianRaw();
    const float v = detail::sharpCountsToVolts(raw, adc_.maxRaw(), adc_.referenceVolts());
    uint16_t q = kAbsent;
    if (!detail::sharpAbsentAt(raw, adc_.maxRaw(), v)) {
      float d;
      q = model_.distanceQ(v, d);
      if (q > model_.maxQ_) q = uint16_t(model_.maxQ_ + 1u);
      if (q < model_.minQ_) q = uint16_t(model_.minQ_ - 1u);
    }
    q_ = q;
  }

  Analog& adc_;
  SharpIrModel model_;
  uint16_t raw_[N];  // newest first
  uint32_t nextUs_;
  uint16_t periodUs_;
  uint16_t q_;  // the filtered reading, or a state (see above)
};

// Out-of-class definitions so the constants may be bound to references before C++17.
template <typename Analog, uint8_t N>
constexpr uint32_t SharpIr<Analog, N>::kWarmUpUs;
template <typename Analog, uint8_t N>
constexpr uint32_t SharpIr<Analog, N>::kDefaultSamplePeriodUs;
template <typename Analog, uint8_t N>
constexpr uint16_t SharpIr<Analog, N>::kAbsent;
template <typename Analog, uint8_t N>
constexpr uint16_t SharpIr<Analog, N>::kNotStarted;
template <typename Analog, uint8_t N>
constexpr uint16_t SharpIr<Analog, N>::kFilling;

}  // namespace encoderless

#endif  // ENCODERLESS_SENSE_SHARP_IR_H
