// sim::Board on top of the virtual robot's World: servo pins drive the servo models (by the robot
// file's pins; servoWrite through the models' own frames, servoPulse at once), the IR ranger is on its analog channel, the MPU6050 model sits on the world's I2C
// bus, a push button on its digital pin (active low, pull-up), 4 KB of EEPROM (optionally loaded
// from and saved to a file), serial output collected in a string (and optionally echoed to
// stdout) and serial input from a scripted string. Host-only (C++17).
#ifndef ENCODERLESS_SIM_ROBOT_BOARD_H
#define ENCODERLESS_SIM_ROBOT_BOARD_H

#include <stddef.h>
#include <stdint.h>

#include <map>
#include <string>
#include <vector>

#include "board.h"
#include "world.h"

namespace sim {

class RobotBoard : public Board {
 public:
  static const uint16_t kEepromSize = 4096;

  /// The world must outlive the board. EEPROM starts erased (0xFF).
  explicit RobotBoard(World& world);

  // --- sim::Board ---
  uint64_t nowUs() const override { return world_.nowUs(); }
  void advanceTo(uint64_t simUs) override;
  void servoWrite(uint8_t pin, uint16_t pulseUs) override;
  void servoStop(uint8_t pin) override;
  void servoPulse(uint8_t pin, uint16_t pulseUs) override;
  /// The left servo's frame_phase_ms (mod its frame period), in µs.
  uint32_t servoFramePhaseUs() const override;
  uint16_t analogRead(uint8_t channel) override;
  int digitalRead(uint8_t pin) override;
  encoderless::fakes::FakeI2cBus& i2c() override { return world_.i2c(); }
  uint8_t* eeprom() override { return eeprom_.data(); }
  uint16_t eepromSize() const override { return kEepromSize; }
  void serialWrite(const char* data, size_t n) override;
  int serialRead() override;

  // --- test and harness controls ---
  World& world() { return world_; }
  /// Hold the button down (reads LOW) or release it.
  void setButtonPressed(bool pressed) { button_ = pressed; }
  /// Level of any other digital input pin (default 1, pull-up).
  void setDigitalInput(uint8_t pin, int level) { inputs_[pin] = level; }
  /// Bytes the sketch will read from Serial, in order.
  void addSerialInput(const std::string& s) { serialIn_ += s; }
  /// Everything the sketch printed.
  const std::string& serialOutput() const { return serialOut_; }
  void clearSerialOutput() { serialOut_.clear(); }
  /// Also copy serial output to stdout as it comes.
  void setEchoSerial(bool on) { echo_ = on; }
  /// EEPROM from a file (missing file: stays erased; returns false). Short files fill the start.
  bool loadEeprom(const std::string& path);
  /// EEPROM to a file (4096 bytes); false on failure.
  bool saveEeprom(const std::string& path) const;
  /// Pulse width last written to a pin (0 if none or stopped), for tests.
  uint16_t lastPulseUs(uint8_t pin) const;
  /// Servo writes to pins that have no servo attached in the robot file.
  uint32_t strayServoWrites() const { return stray_; }

 private:
  World& world_;
  std::vector<uint8_t> eeprom_;
  std::string serialIn_, serialOut_;
  size_t serialPos_ = 0;
  bool echo_ = false, button_ = false;
  std::map<uint8_t, int> inputs_;
  std::map<uint8_t, uint16_t> pulses_;
  uint32_t stray_ = 0;
};

}  // namespace sim

#endif  // ENCODERLESS_SIM_ROBOT_BOARD_H
