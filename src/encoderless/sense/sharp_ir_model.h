// Inverse model of the Sharp GP2Y0A21YK0F ranger, v = K/d + C (volts, cm), and the turn of an
// ADC reading into a distance that is either Ok or flagged (out of range, too close, sensor absent).
//
// What one reading can and cannot tell (the sensor's curve is not one-to-one):
//  - past ~80 cm the output is flat (0.25-0.4 V): "farther than the range" is detectable, the
//    distance is not. Reported as OutOfRange.
//  - between ~6 and ~10 cm the output rises to its peak (~3.1 V at 5-7 cm): such readings are
//    above the model's voltage at minCm, so "closer than the range" is detectable. TooClose.
//  - below ~6 cm the curve folds back: at 1-3 cm the sensor gives 1.2-2.9 V, the same as 8-20 cm.
//    A single reading CANNOT tell these apart; only history can (see fold_back_guard.h).
//  - ADC at a rail (shorted output, or 0 V because the sensor has no supply) is detectable:
//    SensorAbsent. An unplugged output pin without a pull-down floats and may read anything; a
//    single reading cannot tell, a large spread inside the median window hints at it
//    (SharpIr::spreadRaw()).
#ifndef ENCODERLESS_SENSE_SHARP_IR_MODEL_H
#define ENCODERLESS_SENSE_SHARP_IR_MODEL_H

#include <math.h>
#include <stdint.h>

#include "../core/numeric.h"
#include "../core/status.h"

namespace encoderless {

/// The thesis's generic constants (fitted on GNBot sensors from their 10 and 40 cm points).
constexpr float kSharpDefaultKVoltCm = 21.6f;
constexpr float kSharpDefaultCVolts = 0.16f;
/// Rated range of the GP2Y0A21YK0F (datasheet), cm.
constexpr float kSharpMinCm = 10.0f;
constexpr float kSharpMaxCm = 80.0f;
/// Outside these output voltages there is no GP2Y0A21 behind the pin: the far-field output stays
/// above ~0.2 V and the peak near 5-7 cm is ~3.1 V (datasheet fig. 2, GNBot logs 3.07-3.14 V).
constexpr float kSharpAbsentBelowVolts = 0.1f;
constexpr float kSharpAbsentAboveVolts = 3.6f;

namespace detail {
/// ADC count to volts as the AVR ADC defines it (ADC = Vin * 1024 / Vref): raw * ref / (maxRaw + 1),
/// so count 1023 is one LSB below the reference. The same transfer as adcToVolts() in
/// arduino/analog_pin.h, repeated here because sense/ must not depend on arduino/.
constexpr float sharpCountsToVolts(uint16_t raw, uint16_t maxRaw, float referenceVolts) {
  return float(raw) * referenceVolts / (float(maxRaw) + 1.0f);
}
}  // namespace detail

/// True when a raw reading cannot come from a working sensor: within 1/64 of full scale of a
/// rail (shorted or unpowered), or outside kSharpAbsentBelowVolts..kSharpAbsentAboveVolts.
inline bool sharpLooksAbsent(uint16_t raw, uint16_t maxRaw, float referenceVolts) {
  const uint16_t margin = uint16_t(maxRaw / 64u);
  if (raw <= margin || raw >= uint16_t(maxRaw - margin)) return true;
  const float v = detail::sharpCountsToVolts(raw, maxRaw, referenceVolts);
  return v < kSharpAbsentBelowVolts || v > kSharpAbsentAboveVolts;
}

/// v = K/d + C with the range in which distances are trusted. Defaults: the thesis's constants
/// and the datasheet's 10-80 cm. Fit your own sensor (sharp_ir_fit.h): units differ by ~10 %.
class SharpIrModel {
 public:
  constexpr SharpIrModel(float kVoltCm = kSharpDefaultKVoltCm, float cVolts = kSharpDefaultCVolts,
                         float minCm = kSharpMinCm, float maxCm = kSharpMaxCm)
      : k_(kVoltCm), c_(cVolts), minCm_(minCm), maxCm_(maxCm) {}

  constexpr float kVoltCm() const { return k_; }
  constexpr float cVolts() const { return c_; }
  constexpr float minCm() const { return minCm_; }
  constexpr float maxCm() const { return maxCm_; }
  void setRangeCm(float minCm, float maxCm) {
    minCm_ = minCm;
    maxCm_ = maxCm;
  }

  /// Model output in volts at distanceCm (> 0); no range check.
  float voltsAtCm(float distanceCm) const { return k_ / distanceCm + c_; }

  /// K / (v - C) in cm with no range check; NaN when v <= C (no finite distance gives it).
  /// For fit error tables; robot code wants toDistanceCm().
  float distanceCmUnchecked(float volts) const { return volts > c_ ? k_ / (volts - c_) : NAN; }

  /// Distance for a voltage. Returns Ok (cm set), OutOfRange (cm = maxCm, a bound: the target is
  /// farther or absent), TooClose (cm = minCm, a bound) or InvalidArgument (NaN volts; cm = NaN).
  /// A fold-back reading (target at 1-3 cm) comes back Ok and wrong: see the file comment.
  Status toDistanceCm(float volts, float& cm) const {
    if (!isFiniteF(volts)) {
      cm = NAN;
      return Status::InvalidArgument;
    }
    // Compare in volts (the model is decreasing in d): no division when the answer is a flag, and
    // v <= C (no finite distance) lands in OutOfRange.
    if (volts < voltsAtCm(maxCm_)) {
      cm = maxCm_;
      return Status::OutOfRange;
    }
    if (volts > voltsAtCm(minCm_)) {
      cm = minCm_;
      return Status::TooClose;
    }
    cm = k_ / (volts - c_);
    return Status::Ok;
  }

  /// Distance for a raw ADC reading: SensorAbsent (cm = NaN) when the raw value is at a rail or
  /// outside any GP2Y0A21 output, else as toDistanceCm().
  Status rawToDistanceCm(uint16_t raw, uint16_t maxRaw, float referenceVolts, float& cm) const {
    if (sharpLooksAbsent(raw, maxRaw, referenceVolts)) {
      cm = NAN;
      return Status::SensorAbsent;
    }
    return toDistanceCm(detail::sharpCountsToVolts(raw, maxRaw, referenceVolts), cm);
  }

 private:
  float k_, c_, minCm_, maxCm_;
};

}  // namespace encoderless

#endif  // ENCODERLESS_SENSE_SHARP_IR_MODEL_H
