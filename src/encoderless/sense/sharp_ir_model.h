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
  return float(raw) * referenceVolts / float(uint32_t(maxRaw) + 1u);
}
}  // namespace detail

namespace detail {
/// A range bound in cm as 8.8 fixed point (1/256 cm, 1/256..255.7 cm): a model is 12 bytes, not
/// 16. (The ends are left free for SharpIr's codes just outside the range.)
constexpr uint16_t kSharpCmQMax = 0xFFB0u;
ENCODERLESS_ALWAYS_INLINE constexpr uint16_t sharpCmQ(float cm) {
  return cm < 1.0f / 256.0f ? uint16_t(1) : cm >= float(kSharpCmQMax) / 256.0f ? kSharpCmQMax
                                                                                : uint16_t(cm * 256.0f + 0.5f);
}
/// SensorAbsent test on a raw count and its volts (see sharpLooksAbsent).
ENCODERLESS_AVR_NOINLINE inline bool sharpAbsentAt(uint16_t raw, uint16_t maxRaw, float volts) {
  const uint16_t margin = uint16_t(maxRaw / 64u);
  // volts >= 0 here: its bits order like the value, so the two bounds are integer compares.
  return raw <= margin || raw >= uint16_t(maxRaw - margin) || bitsOf(volts) < bitsOf(kSharpAbsentBelowVolts) ||
         bitsOf(volts) > bitsOf(kSharpAbsentAboveVolts);
}
}  // namespace detail

/// True when a raw reading cannot come from a working sensor: within 1/64 of full scale of a
/// rail (shorted or unpowered), or outside kSharpAbsentBelowVolts..kSharpAbsentAboveVolts.
inline bool sharpLooksAbsent(uint16_t raw, uint16_t maxRaw, float referenceVolts) {
  return detail::sharpAbsentAt(raw, maxRaw, detail::sharpCountsToVolts(raw, maxRaw, referenceVolts));
}

/// v = K/d + C with the range in which distances are trusted. Defaults: the thesis's constants
/// and the datasheet's 10-80 cm. Fit your own sensor (sharp_ir_fit.h): units differ by ~10 %.
/// The range is kept to 1/256 cm, within 1/256..255.7 cm.
template <typename Analog, uint8_t N>
class SharpIr;

class SharpIrModel {
 public:
  constexpr SharpIrModel(float kVoltCm = kSharpDefaultKVoltCm, float cVolts = kSharpDefaultCVolts,
                         float minCm = kSharpMinCm, float maxCm = kSharpMaxCm)
      : k_(kVoltCm), c_(cVolts), minQ_(detail::sharpCmQ(minCm)), maxQ_(detail::sharpCmQ(maxCm)) {}

  constexpr float kVoltCm() const { return k_; }
  constexpr float cVolts() const { return c_; }
  constexpr float minCm() const { return float(minQ_) * (1.0f / 256.0f); }
  constexpr float maxCm() const { return float(maxQ_) * (1.0f / 256.0f); }
  /// New K and C, the range kept (what the fits in sharp_ir_fit.h set).
  void setCurve(float kVoltCm, float cVolts) {
    k_ = kVoltCm;
    c_ = cVolts;
  }
  void setRangeCm(float minCm, float maxCm) {
    minQ_ = detail::sharpCmQ(minCm);
    maxQ_ = detail::sharpCmQ(maxCm);
  }

  /// Model output in volts at distanceCm (> 0); no range check.
  ENCODERLESS_AVR_NOINLINE float voltsAtCm(float distanceCm) const { return k_ / distanceCm + c_; }

  /// K / (v - C) in cm with no range check; NaN when v <= C (no finite distance gives it).
  /// For fit error tables; robot code wants toDistanceCm().
  float distanceCmUnchecked(float volts) const { return volts > c_ ? k_ / (volts - c_) : NAN; }

  /// Distance for a voltage. Returns Ok (cm set), OutOfRange (cm = maxCm, a bound: the target is
  /// farther or absent), TooClose (cm = minCm, a bound) or InvalidArgument (NaN volts; cm = NaN).
  /// The range test is on the distance rounded to the range's 1/256 cm (one division in all).
  /// A fold-back reading (target at 1-3 cm) comes back Ok and wrong: see the file comment.
  ENCODERLESS_AVR_NOINLINE Status toDistanceCm(float volts, float& cm) const {
    if (!isFiniteF(volts)) {
      cm = NAN;
      return Status::InvalidArgument;
    }
    float d;
    const uint16_t q = distanceQ(volts, d);
    Status s = Status::Ok;
    uint16_t bound = maxQ_;
    if (q > bound) s = Status::OutOfRange;
    else if (q < minQ_) s = Status::TooClose, bound = minQ_;
    cm = s == Status::Ok ? d : float(bound) * (1.0f / 256.0f);
    return s;
  }

  /// Distance for a raw ADC reading: SensorAbsent (cm = NaN) when the raw value is at a rail or
  /// outside any GP2Y0A21 output, else as toDistanceCm().
  ENCODERLESS_AVR_NOINLINE Status rawToDistanceCm(uint16_t raw, uint16_t maxRaw, float referenceVolts,
                                                  float& cm) const {
    const float v = detail::sharpCountsToVolts(raw, maxRaw, referenceVolts);
    if (detail::sharpAbsentAt(raw, maxRaw, v)) {
      cm = NAN;
      return Status::SensorAbsent;
    }
    return toDistanceCm(v, cm);
  }

 private:
  template <typename Analog, uint8_t N>
  friend class SharpIr;  // keeps its reading in the same 1/256 cm

  /// d = K / (v - C), and d rounded to 1/256 cm (the range test), or 0xFFFF when v <= C (no finite
  /// distance gives it) or past 255 cm.
  ENCODERLESS_AVR_NOINLINE uint16_t distanceQ(float volts, float& d) const {
    const float u = volts - c_;
    d = k_ / u;
    // u > 0 and 0 <= d < 255.99 as integer tests on the bits (a negative d has the sign bit set).
    return isPositiveFinite(u) && bitsOf(d) < bitsOf(255.99f) ? uint16_t(d * 256.0f + 0.5f) : uint16_t(0xFFFFu);
  }

  float k_, c_;
  uint16_t minQ_, maxQ_;  // the range, 8.8 fixed-point cm
};

}  // namespace encoderless

#endif  // ENCODERLESS_SENSE_SHARP_IR_MODEL_H
