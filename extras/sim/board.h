// What the native Arduino runtime (extras/sim/arduino/) and the firmware harness need from a
// simulated robot: simulated time, servo pins, analog and digital inputs, the I2C bus, EEPROM and
// the serial port. The virtual robot implements it; tests may implement it with simpler fakes.
#ifndef ENCODERLESS_SIM_BOARD_H
#define ENCODERLESS_SIM_BOARD_H

#include <stddef.h>
#include <stdint.h>

#include "fakes/fake_i2c_bus.h"

namespace sim {

class Board {
 public:
  virtual ~Board() {}
  /// Simulated time since power-up, microseconds.
  virtual uint64_t nowUs() const = 0;
  /// Run the world (physics, sensors) up to simUs (>= nowUs()).
  virtual void advanceTo(uint64_t simUs) = 0;
  /// From now on the pin sends servo pulses of this width (µs) every 20 ms frame.
  virtual void servoWrite(uint8_t pin, uint16_t pulseUs) = 0;
  /// The pin stops sending pulses (a continuous-rotation servo then stops).
  virtual void servoStop(uint8_t pin) = 0;
  /// One pulse of this width (µs) has just ended on the pin: a servo acts on a pulse when it has
  /// seen all of it, so it acts on this one now (and keeps doing so until the next pulse or
  /// servoStop). The firmware harness and the native runtime's pulse train (Costs::servoPulse)
  /// call it at every falling edge. A board without a pulse model takes it as a servoWrite.
  virtual void servoPulse(uint8_t pin, uint16_t pulseUs) { servoWrite(pin, pulseUs); }
  /// Where the native runtime's pulse train puts its 20 ms frames after the Servo timer starts:
  /// this many µs (0..19,999) after the Servo library's own first frame. 0 is the library as it
  /// is; the virtual robot takes its left servo's frame phase, which stands for the phase between
  /// the MPU6050's own sample clock and the AVR's timer (a random one in --population).
  virtual uint32_t servoFramePhaseUs() const { return 0; }
  /// One 10-bit conversion (0..1023, 5 V reference) of analog channel 0..15 (A0 = channel 0).
  virtual uint16_t analogRead(uint8_t channel) = 0;
  /// Level of a digital input pin (1 = HIGH). Unconnected pins with pull-up read 1.
  virtual int digitalRead(uint8_t pin) = 0;
  /// The I2C bus the MPU6050 model sits on.
  virtual encoderless::fakes::FakeI2cBus& i2c() = 0;
  /// EEPROM contents (persisted by the board between runs if it wants).
  virtual uint8_t* eeprom() = 0;
  virtual uint16_t eepromSize() const = 0;
  /// UART0 out (what the sketch prints) and in (-1 when nothing is waiting).
  virtual void serialWrite(const char* data, size_t n) = 0;
  virtual int serialRead() = 0;
};

}  // namespace sim

#endif  // ENCODERLESS_SIM_BOARD_H
