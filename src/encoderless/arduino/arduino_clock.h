// Clock seam (core/seams.h) over micros(). Only sketches and explicitly blocking convenience
// wrappers read the clock; components take nowUs as an argument.
#ifndef ENCODERLESS_ARDUINO_ARDUINO_CLOCK_H
#define ENCODERLESS_ARDUINO_ARDUINO_CLOCK_H

#if defined(ARDUINO)
#include <Arduino.h>
#include <stdint.h>

namespace encoderless {

class ArduinoClock {
 public:
  /// Microseconds since reset; wraps every 71.6 min (use elapsedUs() for differences).
  /// 4 µs resolution on a 16 MHz AVR.
  uint32_t micros() const { return uint32_t(::micros()); }
};

}  // namespace encoderless
#endif  // ARDUINO

#endif  // ENCODERLESS_ARDUINO_ARDUINO_CLOCK_H
