// A register-level MPU6050 for unit tests: registers that keep what is written (auto-increment),
// WHO_AM_I, FIFO_COUNT and a FIFO the test fills (FIFO_R_W a streaming port). No clock: samples
// come when the test pushes them.
#ifndef ENCODERLESS_TEST_FAKE_MPU6050_H
#define ENCODERLESS_TEST_FAKE_MPU6050_H

#include <stdint.h>
#include <string.h>

#include <deque>

#include "fake_i2c_bus.h"

namespace encoderless {
namespace fakes {

class FakeMpu : public I2cDeviceModel {
 public:
  FakeMpu() {
    memset(regs, 0, sizeof(regs));
    regs[0x6B] = 0x40;
    regs[0x75] = 0x68;
  }
  void selectRegister(uint8_t reg) override { ptr = reg; }
  void writeByte(uint8_t v) override {
    if (ptr == 0x6A && (v & 0x04)) fifo.clear();
    regs[ptr] = ptr == 0x6A ? uint8_t(v & 0xF0) : v;
    ptr = uint8_t(ptr + 1);
  }
  uint8_t readByte() override {
    uint8_t v;
    if (ptr == 0x72) {
      v = uint8_t(fifo.size() >> 8);
    } else if (ptr == 0x73) {
      v = uint8_t(fifo.size());
    } else if (ptr == 0x74) {
      v = fifo.empty() ? 0 : fifo.front();
      if (!fifo.empty()) fifo.pop_front();
      return v;  // streaming port: the pointer stays
    } else if (ptr == 0x3A) {
      v = regs[0x3A];
      regs[0x3A] = 0;
    } else {
      v = regs[ptr];
    }
    ptr = uint8_t(ptr + 1);
    return v;
  }
  void pushSample(int16_t raw) {
    fifo.push_back(uint8_t(uint16_t(raw) >> 8));
    fifo.push_back(uint8_t(raw));
  }
  uint8_t regs[128];
  uint8_t ptr = 0;
  std::deque<uint8_t> fifo;
};

}  // namespace fakes
}  // namespace encoderless

#endif  // ENCODERLESS_TEST_FAKE_MPU6050_H
