// Host-side I2C bus holding register-level device models by 7-bit address. Used by the unit tests
// and, unchanged, by the simulator's virtual robot and the firmware harness (a device model sees
// the same byte-level protocol a real chip sees on the wire).
#ifndef ENCODERLESS_TEST_FAKE_I2C_BUS_H
#define ENCODERLESS_TEST_FAKE_I2C_BUS_H

#include <stdint.h>

#include "encoderless/core/status.h"

namespace encoderless {
namespace fakes {

/// A device on the bus, as it sees the wire: a register pointer is selected by the first byte of a
/// write; further written bytes and read bytes go through writeByte()/readByte(), and the device
/// decides how the pointer advances (auto-increment, streaming ports...).
class I2cDeviceModel {
 public:
  virtual ~I2cDeviceModel() {}
  virtual void selectRegister(uint8_t reg) = 0;
  virtual void writeByte(uint8_t value) = 0;
  virtual uint8_t readByte() = 0;
};

/// Models the I2cBus seam (see src/encoderless/core/seams.h).
class FakeI2cBus {
 public:
  static const uint8_t kMaxDevices = 4;

  /// Attach a device model at a 7-bit address (replaces any device there).
  void attach(uint8_t addr7, I2cDeviceModel* dev) {
    for (uint8_t i = 0; i < kMaxDevices; ++i)
      if (devs_[i] && addrs_[i] == addr7) {
        devs_[i] = dev;
        return;
      }
    for (uint8_t i = 0; i < kMaxDevices; ++i)
      if (!devs_[i]) {
        devs_[i] = dev;
        addrs_[i] = addr7;
        return;
      }
  }
  void detach(uint8_t addr7) {
    for (uint8_t i = 0; i < kMaxDevices; ++i)
      if (devs_[i] && addrs_[i] == addr7) devs_[i] = nullptr;
  }
  /// The device model at a 7-bit address, or nullptr. The firmware harness's TWI slave puts it on
  /// simavr's bus byte by byte (so fault injection below does not apply there).
  I2cDeviceModel* device(uint8_t addr7) const { return find(addr7); }

  // Fault injection: the next `n` transfers fail with the given status (BusNack, BusTimeout or
  // BusError) without reaching the device. failAlways() keeps failing until clearFaults().
  void failNext(uint16_t n, Status s) {
    failCount_ = n;
    failStatus_ = s;
    failForever_ = false;
  }
  void failAlways(Status s) {
    failStatus_ = s;
    failForever_ = true;
  }
  void clearFaults() {
    failCount_ = 0;
    failForever_ = false;
  }

  Status read(uint8_t addr7, uint8_t reg, uint8_t* buf, uint8_t len) {
    ++transfers_;
    bytesRead_ += len;
    I2cDeviceModel* d = find(addr7);
    Status f = injected();
    if (f != Status::Ok) return f;
    if (!d) return Status::BusNack;
    d->selectRegister(reg);
    for (uint8_t i = 0; i < len; ++i) buf[i] = d->readByte();
    return Status::Ok;
  }

  Status write(uint8_t addr7, uint8_t reg, const uint8_t* buf, uint8_t len) {
    ++transfers_;
    bytesWritten_ += len;
    I2cDeviceModel* d = find(addr7);
    Status f = injected();
    if (f != Status::Ok) return f;
    if (!d) return Status::BusNack;
    d->selectRegister(reg);
    for (uint8_t i = 0; i < len; ++i) d->writeByte(buf[i]);
    return Status::Ok;
  }

  uint32_t transfers() const { return transfers_; }
  uint32_t bytesRead() const { return bytesRead_; }
  uint32_t bytesWritten() const { return bytesWritten_; }

 private:
  I2cDeviceModel* find(uint8_t addr7) const {
    for (uint8_t i = 0; i < kMaxDevices; ++i)
      if (devs_[i] && addrs_[i] == addr7) return devs_[i];
    return nullptr;
  }
  Status injected() {
    if (failForever_) return failStatus_;
    if (failCount_ > 0) {
      --failCount_;
      return failStatus_;
    }
    return Status::Ok;
  }

  I2cDeviceModel* devs_[kMaxDevices] = {};
  uint8_t addrs_[kMaxDevices] = {};
  uint16_t failCount_ = 0;
  Status failStatus_ = Status::BusNack;
  bool failForever_ = false;
  uint32_t transfers_ = 0, bytesRead_ = 0, bytesWritten_ = 0;
};

}  // namespace fakes
}  // namespace encoderless

#endif  // ENCODERLESS_TEST_FAKE_I2C_BUS_H
