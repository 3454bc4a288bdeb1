// Native Servo with the Arduino Servo API over sim::Board::servoWrite/servoStop: attach() starts
// 50 Hz pulses on the pin (1500 µs until written, as the Arduino library), writeMicroseconds()
// clamps to [min, max], write() below MIN_PULSE_WIDTH is an angle 0..180 mapped onto [min, max],
// detach() stops the pulses. With the compute model (arduino_sim::Costs::compute) a write costs
// the AVR's time for the call and for the computation before it (a repeat, the computation only);
// with Costs::servoPulse the runtime makes the AVR Servo library's pulse train (one timer, 20 ms
// frames from the first attach, channels one after the other in the order the Servo objects were
// made, each pulse with the width its channel had at its rise) and hands each pulse to the board
// when it ends (Board::servoPulse); a detached servo stops when its next pulse is missing.
#ifndef ARDUINO_SIM_SERVO_H
#define ARDUINO_SIM_SERVO_H

#include "Arduino.h"

#define MIN_PULSE_WIDTH 544
#define MAX_PULSE_WIDTH 2400
#define DEFAULT_PULSE_WIDTH 1500
#define REFRESH_INTERVAL 20000
#define MAX_SERVOS 48
#define INVALID_SERVO 255

class Servo {
 public:
  Servo();
  uint8_t attach(int pin);
  uint8_t attach(int pin, int minUs, int maxUs);
  void detach();
  void write(int value);
  void writeMicroseconds(int us);
  /// Not in the Arduino API: encoderless::ServoPin calls it instead of writeMicroseconds() when
  /// the width is the one already being sent. Nothing changes on the pin; the compute model
  /// charges the step's computation as at a write (without the write call's own time).
  void repeatMicroseconds(int us);
  int read();
  int readMicroseconds();
  bool attached();

 private:
  uint8_t channel_;
  uint8_t pin_ = 0;
  bool attached_ = false;
  uint16_t minUs_ = MIN_PULSE_WIDTH, maxUs_ = MAX_PULSE_WIDTH;
  uint16_t pulseUs_ = DEFAULT_PULSE_WIDTH;
};

#endif  // ARDUINO_SIM_SERVO_H
