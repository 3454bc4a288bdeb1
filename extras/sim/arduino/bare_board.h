// arduino_sim::BareBoard: the simplest sim::Board, with no physics. Time only moves when the
// sketch spends it; servo commands are logged with their time; analog channels and digital inputs
// hold values a test sets; an I2C bus to attach device models to; 4 KB of EEPROM (erased, or
// loaded from a file); serial output kept (and optionally echoed to stdout without the '\r's);
// serial input from a string. For runtime tests and for running sketches without the robot.
#ifndef ARDUINO_SIM_BARE_BOARD_H
#define ARDUINO_SIM_BARE_BOARD_H

#include <stdint.h>
#include <stdio.h>

#include <map>
#include <string>
#include <vector>

#include "../board.h"

namespace arduino_sim {

class BareBoard : public sim::Board {
 public:
  static const uint16_t kEepromSize = 4096;

  struct ServoEvent {
    uint64_t timeUs;
    uint8_t pin;
    uint16_t pulseUs;  ///< 0 = stopped
  };

  BareBoard() : eeprom_(kEepromSize, 0xFF) {}

  // --- sim::Board ---
  uint64_t nowUs() const override { return now_; }
  void advanceTo(uint64_t simUs) override {
    if (simUs > now_) now_ = simUs;
    ++advances_;
  }
  void servoWrite(uint8_t pin, uint16_t pulseUs) override {
    pulses_[pin] = pulseUs;
    servoLog_.push_back(ServoEvent{now_, pin, pulseUs});
  }
  void servoStop(uint8_t pin) override {
    pulses_[pin] = 0;
    servoLog_.push_back(ServoEvent{now_, pin, 0});
  }
  uint16_t analogRead(uint8_t channel) override {
    ++analogReads_;
    auto it = analog_.find(channel);
    return it == analog_.end() ? 0 : it->second;
  }
  int digitalRead(uint8_t pin) override {
    auto it = digital_.find(pin);
    return it == digital_.end() ? 1 : it->second;
  }
  encoderless::fakes::FakeI2cBus& i2c() override { return bus_; }
  uint8_t* eeprom() override { return eeprom_.data(); }
  uint16_t eepromSize() const override { return kEepromSize; }
  void serialWrite(const char* data, size_t n) override {
    out_.append(data, n);
    if (echo_)
      for (size_t i = 0; i < n; ++i)
        if (data[i] != '\r') fputc(data[i], stdout);
  }
  int serialRead() override { return inPos_ < in_.size() ? (unsigned char)in_[inPos_++] : -1; }

  // --- controls ---
  void setAnalog(uint8_t channel, uint16_t raw) { analog_[channel] = raw; }
  void setDigital(uint8_t pin, int level) { digital_[pin] = level; }
  void addSerialInput(const std::string& s) { in_ += s; }
  void setEcho(bool on) { echo_ = on; }
  const std::string& serialOutput() const { return out_; }
  void clearSerialOutput() { out_.clear(); }
  const std::vector<ServoEvent>& servoLog() const { return servoLog_; }
  /// Pulse width last written to a pin (0 if none or stopped).
  uint16_t lastPulseUs(uint8_t pin) const {
    auto it = pulses_.find(pin);
    return it == pulses_.end() ? 0 : it->second;
  }
  uint64_t advances() const { return advances_; }
  uint64_t analogReads() const { return analogReads_; }
  /// EEPROM from a file (false if it cannot be read: stays as it is); to a file.
  bool loadEeprom(const std::string& path) {
    FILE* f = fopen(path.c_str(), "rb");
    if (!f) return false;
    const size_t n = fread(eeprom_.data(), 1, eeprom_.size(), f);
    fclose(f);
    return n > 0;
  }
  bool saveEeprom(const std::string& path) const {
    FILE* f = fopen(path.c_str(), "wb");
    if (!f) return false;
    const bool ok = fwrite(eeprom_.data(), 1, eeprom_.size(), f) == eeprom_.size();
    return fclose(f) == 0 && ok;
  }

 private:
  uint64_t now_ = 0, advances_ = 0, analogReads_ = 0;
  std::vector<uint8_t> eeprom_;
  encoderless::fakes::FakeI2cBus bus_;
  std::map<uint8_t, uint16_t> analog_, pulses_;
  std::map<uint8_t, int> digital_;
  std::vector<ServoEvent> servoLog_;
  std::string out_, in_;
  size_t inPos_ = 0;
  bool echo_ = false;
};

}  // namespace arduino_sim

#endif  // ARDUINO_SIM_BARE_BOARD_H
