// ServoOutput seam (core/seams.h) over any class with the Arduino Servo API (Servo, ESP32Servo,
// the project's extras/ Servo-compatible library): attach(pin, minUs, maxUs), writeMicroseconds(),
// detach(). Templated, so this header does not include Servo.h: the sketch picks the library.
// The servo is attached on the first writeMicroseconds() and detached by stop(), so a
// continuous-rotation servo gets no pulses at all (it stands still, whatever its trim). A width
// already being sent is not written again (the control loop repeats widths every step).
#ifndef ENCODERLESS_ARDUINO_SERVO_PIN_H
#define ENCODERLESS_ARDUINO_SERVO_PIN_H

#include <stddef.h>
#include <stdint.h>

namespace encoderless {
namespace detail {
struct PlaceServo {};

// A Servo class with a repeatMicroseconds(us) member hears of each write ServoPin skips: the
// native simulator's charges the control step's AVR computation there, as at a write. The Arduino
// libraries have no such member, so this costs them nothing.
template <typename S>
inline auto servoRepeat(S& s, uint16_t us, int) -> decltype(s.repeatMicroseconds(us), void()) {
  s.repeatMicroseconds(us);
}
template <typename S>
inline void servoRepeat(S&, uint16_t, long) {}
}  // namespace detail
}  // namespace encoderless

/// Placement with a tag of this library's own, so that <new> is not needed.
inline void* operator new(size_t, encoderless::detail::PlaceServo, void* where) noexcept { return where; }

namespace encoderless {

template <typename ServoT>
class ServoPin {
 public:
  /// pin: the signal pin. minUs/maxUs: the pulse limits handed to attach() (the Servo library
  /// clamps writes to them; 544/2400 µs are its defaults).
  // The servo object is made on first use, not here: Servo's constructor is not constexpr, and a
  // member with such a constructor makes a global robot run ~3 KB of start-up code on AVR instead
  // of being laid out by the compiler. (It is never destroyed: Servo libraries have trivial
  // destructors, and the robot lives as long as the sketch.)
  constexpr explicit ServoPin(uint8_t pin, uint16_t minUs = 544, uint16_t maxUs = 2400)
      : storage_{}, pin_(pin), minUs_(minUs), maxUs_(maxUs) {}

  /// Starts (attaching if needed) or keeps pulsing at pulseUs (µs). Blocks on nothing. Writing the
  /// width already being sent leaves the Servo library alone (a write converts to timer ticks
  /// with interrupts off).
  void writeMicroseconds(uint16_t pulseUs) {
    if (active_ && pulseUs == pulseUs_) {
      detail::servoRepeat(servo(), pulseUs, 0);
      return;
    }
    if (!active_) {
      servo().attach(pin_, minUs_, maxUs_);
      active_ = true;
    }
    servo().writeMicroseconds(pulseUs);
    pulseUs_ = pulseUs;
  }

  /// No pulses at all from now on (detach). Safe to call when already stopped.
  void stop() {
    if (active_) servo().detach();
    active_ = false;
  }

  /// True while pulses are being sent.
  bool active() const { return active_; }
  /// The last pulse width written (µs), 0 before the first write.
  uint16_t pulseUs() const { return pulseUs_; }
  uint8_t pin() const { return pin_; }
  /// The wrapped servo object (e.g. to call library-specific setup).
  ServoT& servo() {
    if (servo_ == nullptr) servo_ = new (detail::PlaceServo(), storage_) ServoT();
    return *servo_;
  }

 private:
  alignas(ServoT) unsigned char storage_[sizeof(ServoT)];
  uint8_t pin_;
  uint16_t minUs_, maxUs_;
  uint16_t pulseUs_ = 0;
  bool active_ = false;
  ServoT* servo_ = nullptr;  // into storage_, once made
};

}  // namespace encoderless

#endif  // ENCODERLESS_ARDUINO_SERVO_PIN_H
