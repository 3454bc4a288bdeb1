// AnalogInput seam (core/seams.h) over analogRead(): one conversion per readRaw(), with the
// reference voltage and full-scale count configurable (5 V and 1023 on a 5 V AVR board; set 3.3 V
// on 3.3 V boards, or after analogReference(EXTERNAL)).
#ifndef ENCODERLESS_ARDUINO_ANALOG_PIN_H
#define ENCODERLESS_ARDUINO_ANALOG_PIN_H

#include <stdint.h>

namespace encoderless {

/// Volts for a raw ADC count: raw * referenceVolts / (maxRaw + 1), the AVR datasheet's transfer.
inline float adcToVolts(uint16_t raw, float referenceVolts, uint16_t maxRaw) {
  return float(raw) * referenceVolts / (float(maxRaw) + 1.0f);
}

}  // namespace encoderless

#if defined(ARDUINO)
#include <Arduino.h>

namespace encoderless {

class AnalogPin {
 public:
  /// pin: A0, A1, ... referenceVolts: the ADC reference (V). maxRaw: full-scale count.
  constexpr explicit AnalogPin(uint8_t pin, float referenceVolts = 5.0f, uint16_t maxRaw = 1023)
      : pin_(pin), maxRaw_(maxRaw), referenceVolts_(referenceVolts) {}

  /// One conversion, 0..maxRaw() (about 112 µs on a 16 MHz AVR; blocks for it).
  uint16_t readRaw() { return uint16_t(analogRead(pin_)); }
  /// One conversion in volts.
  float readVolts() { return adcToVolts(readRaw(), referenceVolts_, maxRaw_); }
  uint16_t maxRaw() const { return maxRaw_; }
  float referenceVolts() const { return referenceVolts_; }
  void setReferenceVolts(float v) { referenceVolts_ = v; }
  uint8_t pin() const { return pin_; }

 private:
  uint8_t pin_;
  uint16_t maxRaw_;
  float referenceVolts_;
};

}  // namespace encoderless
#endif  // ARDUINO

#endif  // ENCODERLESS_ARDUINO_ANALOG_PIN_H
