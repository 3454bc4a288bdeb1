// The Robot bundle (encoderless/robot.h) bound to a board: Wire for the MPU6050, two servos of the
// sketch's Servo library, analogRead for the IR ranger, micros() for time. A sketch writes
//   ArduinoRobot<Servo> robot(7, 6, A0);   // left servo pin, right servo pin, IR pin
#ifndef ENCODERLESS_ARDUINO_ARDUINO_ROBOT_H
#define ENCODERLESS_ARDUINO_ARDUINO_ROBOT_H

#if defined(ARDUINO)
#include <Arduino.h>
#include <stdint.h>

#include "../robot.h"
#include "analog_pin.h"
#include "servo_pin.h"
#include "wire_bus.h"

namespace encoderless {

namespace detail {
// Constructed before the Robot base, which keeps references to these.
template <class ServoT>
struct ArduinoRobotSeams {
  constexpr ArduinoRobotSeams(uint8_t leftPin, uint8_t rightPin, uint8_t irPin)
      : leftServoPin(leftPin), rightServoPin(rightPin), irAnalog(irPin) {}
  WireBus bus;
  ServoPin<ServoT> leftServoPin;
  ServoPin<ServoT> rightServoPin;
  AnalogPin irAnalog;
};
}  // namespace detail

template <class ServoT>
class ArduinoRobot : public detail::ArduinoRobotSeams<ServoT>,
                     public Robot<WireBus, ServoPin<ServoT>, ServoPin<ServoT>, AnalogPin> {
  typedef detail::ArduinoRobotSeams<ServoT> Seams;
  typedef Robot<WireBus, ServoPin<ServoT>, ServoPin<ServoT>, AnalogPin> Base;

 public:
  /// Servo signal pins, the IR ranger's analog pin, the MPU6050's address (0x68, or 0x69 with AD0 high).
  constexpr ArduinoRobot(uint8_t leftServoPin, uint8_t rightServoPin, uint8_t irPin, uint8_t imuAddress = 0x68)
      : Seams(leftServoPin, rightServoPin, irPin),
        Base(Seams::bus, Seams::leftServoPin, Seams::rightServoPin, Seams::irAnalog, imuAddress) {}

  /// Wire at 400 kHz with a bus timeout, then Robot::begin(). Returns the gyro's status.
  Status begin() {
    Seams::bus.begin();
    return Base::begin(uint32_t(::micros()));
  }
  /// Robot::update() at micros(); call every loop.
  Status update() { return Base::update(uint32_t(::micros())); }
  /// Blocks until the queued motion is done (bounded by the planner's timeouts).
  Status waitForMotion() {
    for (;;) {
      const Status s = update();
      if (s != Status::Busy) return s;
    }
  }
};

}  // namespace encoderless
#endif  // ARDUINO

#endif  // ENCODERLESS_ARDUINO_ARDUINO_ROBOT_H
