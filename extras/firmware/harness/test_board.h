// A small sim::Board for checking the harness itself, without the virtual robot: a register-file
// device on the I2C bus (an MPU6050's WHO_AM_I and power register), a scripted ADC, a button input
// held low for a while, and a record of every servo command. Host-only (C++17).
#ifndef ENCODERLESS_FIRMWARE_TEST_BOARD_H
#define ENCODERLESS_FIRMWARE_TEST_BOARD_H

#include <stdint.h>

#include <map>
#include <vector>

#include "board.h"

namespace firmware {

/// 128 byte registers with an auto-incrementing pointer, like most I2C sensors.
class RegisterFileDevice : public encoderless::fakes::I2cDeviceModel {
 public:
  RegisterFileDevice() {
    regs[0x6B] = 0x40;  // PWR_MGMT_1 after reset: asleep
    regs[0x75] = 0x68;  // WHO_AM_I
  }
  void selectRegister(uint8_t reg) override { ptr_ = reg & 0x7F; }
  void writeByte(uint8_t v) override {
    regs[ptr_] = v;
    ++writes;
    ptr_ = (ptr_ + 1) & 0x7F;
  }
  uint8_t readByte() override {
    uint8_t v = regs[ptr_];
    ptr_ = (ptr_ + 1) & 0x7F;
    return v;
  }
  uint8_t regs[128] = {};
  uint32_t writes = 0;

 private:
  uint8_t ptr_ = 0;
};

class TestBoard : public sim::Board {
 public:
  // ADC: conversion k on any channel answers (adcStart + k * adcStep) mod 1024 (adcStep 0 = constant).
  uint16_t adcStart = 512, adcStep = 0;
  // Digital inputs read 0 until this time (µs) and 1 afterwards (pull-up, button released).
  uint64_t inputLowUntilUs = 0;

  TestBoard() { bus_.attach(0x68, &mpu); }

  uint64_t nowUs() const override { return now_; }
  void advanceTo(uint64_t simUs) override {
    if (simUs > now_) now_ = simUs;
  }
  void servoWrite(uint8_t pin, uint16_t pulseUs) override {
    lastPulseUs[pin] = pulseUs;
    ++servoWrites[pin];
  }
  void servoStop(uint8_t pin) override { ++servoStops[pin]; }
  uint16_t analogRead(uint8_t channel) override {
    uint16_t v = uint16_t((adcStart + uint32_t(adcConversions) * adcStep) % 1024u);
    ++adcConversions;
    adcChannels.push_back(channel);
    return v;
  }
  int digitalRead(uint8_t) override { return now_ < inputLowUntilUs ? 0 : 1; }
  encoderless::fakes::FakeI2cBus& i2c() override { return bus_; }
  uint8_t* eeprom() override { return ee_; }
  uint16_t eepromSize() const override { return sizeof ee_; }
  void serialWrite(const char*, size_t) override {}
  int serialRead() override { return -1; }

  RegisterFileDevice mpu;
  std::map<uint8_t, uint16_t> lastPulseUs;
  std::map<uint8_t, uint32_t> servoWrites, servoStops;
  uint32_t adcConversions = 0;
  std::vector<uint8_t> adcChannels;

 private:
  encoderless::fakes::FakeI2cBus bus_;
  uint64_t now_ = 0;
  uint8_t ee_[4096] = {};
};

}  // namespace firmware

#endif  // ENCODERLESS_FIRMWARE_TEST_BOARD_H
