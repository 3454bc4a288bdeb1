// ServoOutput seam (core/seams.h) over any class with the Arduino Servo API (Servo, ESP32Servo,
// the project's extras/ Servo-compatible library): attach(pin, minUs, maxUs), writeMicroseconds(),
// detach(). Templated, so this header does not include Servo.h: the sketch picks the library.
// The servo is attached on the first writeMicroseconds() and detached by stop(), so a
// continuous-rotation servo gets no pulses at all (it stands still, whatever its trim).
#ifndef ENCODERLESS_ARDUINO_SERVO_PIN_H
#define ENCODERLESS_ARDUINO_SERVO_PIN_H

#include <stdint.h>

namespace encoderless {

template <typename ServoT>
class ServoPin {
 public:
  /// pin: the signal pin. minUs/maxUs: the pulse limits handed to attach() (the Servo library
  /// clamps writes to them; 544/2400 µs are its defaults).
  explicit ServoPin(uint8_t pin, uint16_t minUs = 544, uint16_t maxUs = 2400)
      : pin_(pin), minUs_(minUs), maxUs_(maxUs) {}

  /// Starts (attaching if needed) or keeps pulsing at pulseUs (µs). Blocks on nothing.
  void writeMicroseconds(uint16_t pulseUs) {
    if (!active_) {
      servo_.attach(pin_, minUs_, maxUs_);
      active_ = true;
    }
    servo_.writeMicroseconds(pulseUs);
    pulseUs_ = pulseUs;
  }

  /// No pulses at all from now on (detach). Safe to call when already stopped.
  void stop() {
    if (active_) servo_.detach();
    active_ = false;
  }

  /// True while pulses are being sent.
  bool active() const { return active_; }
  /// The last pulse width written (µs), 0 before the first write.
  uint16_t pulseUs() const { return pulseUs_; }
  uint8_t pin() const { return pin_; }
  /// The wrapped servo object (e.g. to call library-specific setup).
  ServoT& servo() { return servo_; }

 private:
  ServoT servo_;
  uint8_t pin_;
  uint16_t minUs_, maxUs_;
  uint16_t pulseUs_ = 0;
  bool active_ = false;
};

}  // namespace encoderless

#endif  // ENCODERLESS_ARDUINO_SERVO_PIN_H
