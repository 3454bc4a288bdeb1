// Servo: a small library with the Arduino Servo API, written for the Encoderless tests (Debian ships
// no Servo library). It is a test shim: sketches on real robots use the IDE's Servo library.
//
// Pulses come from one 16-bit timer's compare-A interrupt. The servos are pulsed one after another,
// in the order the Servo objects were constructed, in a frame that repeats every REFRESH_INTERVAL
// (20 ms; longer only if the pulses of all servos do not fit). Resolution is one timer tick: 0.5 us
// at 16 MHz (prescaler 8).
//
// Timer cost:
//   ATmega328P / 168 / 32U4 / 1284 (Uno, Nano, Leonardo...): Timer1 -> no analogWrite on the Timer1
//     PWM pins (D9 and D10 on the Uno and Nano).
//   ATmega2560 / 1280 (Mega): Timer5 -> no analogWrite on D44, D45, D46. Timer5 is the one the IDE's
//     Servo library takes first on the Mega, so sketches keep the same free pins.
// Once a servo is attached the timer stays in servo use (its PWM pins are not restored).
// Pulse timing jitters by a few microseconds when another interrupt (millis, Serial, Wire) is
// running at the moment a pulse should end.
#ifndef ENCODERLESS_EXTRAS_SERVO_H
#define ENCODERLESS_EXTRAS_SERVO_H

#include <stdint.h>

#if !defined(__AVR__)
#error "This Servo library is the Encoderless AVR test shim; the host simulator has its own Servo.h"
#endif

#define MIN_PULSE_WIDTH 544      // us, the pulse of write(0) unless attach(pin, min, max) says otherwise
#define MAX_PULSE_WIDTH 2400     // us, the pulse of write(180)
#define DEFAULT_PULSE_WIDTH 1500 // us, sent by a servo that was never written
#define REFRESH_INTERVAL 20000   // us, the frame period
#define MAX_SERVOS 12            // Servo objects beyond this never attach
#define INVALID_SERVO 255        // what attach() returns when no channel is left

class Servo {
 public:
  /// Takes the next free channel (there are MAX_SERVOS); the pulse starts at DEFAULT_PULSE_WIDTH.
  Servo();

  /// Starts pulsing `pin` (made an OUTPUT). Returns the channel number, or INVALID_SERVO when the
  /// object got no channel.
  uint8_t attach(int pin);
  /// As attach(pin), with the pulse range of write(angle) and the clamp of writeMicroseconds() set
  /// to [minUs, maxUs] (each limited to 1..4000 us; an empty range keeps the defaults).
  uint8_t attach(int pin, int minUs, int maxUs);
  /// Stops pulsing and drives the pin low; a pulse in progress is cut short.
  void detach();

  /// value < MIN_PULSE_WIDTH: an angle in degrees (clamped to 0..180) mapped onto [min, max];
  /// otherwise a pulse width in microseconds, as writeMicroseconds().
  void write(int value);
  /// Pulse width in microseconds, clamped to [min, max]; takes effect from the next pulse.
  void writeMicroseconds(int us);

  /// The current pulse as an angle in degrees, 0..180 (rounded).
  int read();
  /// The current pulse width in microseconds, or 0 when the object has no channel.
  int readMicroseconds();
  /// True while the pin is being pulsed.
  bool attached();

 private:
  uint8_t channel_;
  uint8_t pin_;
  uint16_t minUs_;
  uint16_t maxUs_;
};

#endif  // ENCODERLESS_EXTRAS_SERVO_H
