#include "robot_board.h"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace sim {

RobotBoard::RobotBoard(World& world) : world_(world), eeprom_(kEepromSize, 0xFF) {}

void RobotBoard::advanceTo(uint64_t simUs) { world_.advanceTo(simUs); }

void RobotBoard::servoWrite(uint8_t pin, uint16_t pulseUs) {
  const RobotPins& p = world_.robot().pins;
  pulses_[pin] = pulseUs;
  if (pin == p.leftServo) world_.servoWrite(Side::Left, pulseUs);
  else if (pin == p.rightServo) world_.servoWrite(Side::Right, pulseUs);
  else ++stray_;
}

void RobotBoard::servoPulse(uint8_t pin, uint16_t pulseUs) {
  const RobotPins& p = world_.robot().pins;
  pulses_[pin] = pulseUs;
  if (pin == p.leftServo) world_.servoPulse(Side::Left, pulseUs);
  else if (pin == p.rightServo) world_.servoPulse(Side::Right, pulseUs);
  else ++stray_;
}

uint32_t RobotBoard::servoFramePhaseUs() const {
  const ServoParams& s = world_.robot().left;
  if (!(s.framePeriodMs > 0) || !(s.framePhaseMs > 0)) return 0;
  return uint32_t(std::llround(std::fmod(s.framePhaseMs, s.framePeriodMs) * 1000.0));
}

void RobotBoard::servoStop(uint8_t pin) {
  const RobotPins& p = world_.robot().pins;
  pulses_[pin] = 0;
  if (pin == p.leftServo) world_.servoStop(Side::Left);
  else if (pin == p.rightServo) world_.servoStop(Side::Right);
}

uint16_t RobotBoard::analogRead(uint8_t channel) {
  if (channel == world_.robot().pins.irChannel) return world_.irAdc();
  return 0;  // nothing connected: the input sits near ground
}

int RobotBoard::digitalRead(uint8_t pin) {
  if (pin == world_.robot().pins.button) return button_ ? 0 : 1;
  auto it = inputs_.find(pin);
  return it == inputs_.end() ? 1 : it->second;
}

void RobotBoard::serialWrite(const char* data, size_t n) {
  serialOut_.append(data, n);
  if (echo_) {
    std::fwrite(data, 1, n, stdout);
    std::fflush(stdout);
  }
}

int RobotBoard::serialRead() {
  if (serialPos_ >= serialIn_.size()) return -1;
  return static_cast<unsigned char>(serialIn_[serialPos_++]);
}

bool RobotBoard::loadEeprom(const std::string& path) {
  std::ifstream f(path.c_str(), std::ios::binary);
  if (!f) return false;
  f.read(reinterpret_cast<char*>(eeprom_.data()), kEepromSize);
  return f.gcount() > 0;
}

bool RobotBoard::saveEeprom(const std::string& path) const {
  std::ofstream f(path.c_str(), std::ios::binary);
  if (!f) return false;
  f.write(reinterpret_cast<const char*>(eeprom_.data()), kEepromSize);
  return bool(f);
}

uint16_t RobotBoard::lastPulseUs(uint8_t pin) const {
  auto it = pulses_.find(pin);
  return it == pulses_.end() ? 0 : it->second;
}

}  // namespace sim
