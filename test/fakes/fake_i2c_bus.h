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
  /// The same, only for transfers to one address (up to kMaxDevices addresses at a time; a
  /// further address replaces the oldest entry). Global faults are applied first.
  void failNextAt(uint8_t addr7, uint16_t n, Status s) { setAddrFault(addr7, n, s, false); }
  void failAlwaysAt(uint8_t addr7, Status s) { setAddrFault(addr7, 0, s, true); }
  /// A stuck bus (a slave holding SDA low): every transfer ends in BusTimeout, reaching no
  /// device, until setStuck(false).
  void setStuck(bool stuck) { stuck_ = stuck; }
  bool stuck() const { return stuck_; }
  /// Clears every injected fault, global and per address, and the stuck state.
  void clearFaults() {
    failCount_ = 0;
    failForever_ = false;
    stuck_ = false;
    for (uint8_t i = 0; i < kMaxDevices; ++i) addrFaults_[i] = AddrFault();
  }

  /// Register read: selects reg, then reads len bytes from the device.
  Status read(uint8_t addr7, uint8_t reg, uint8_t* buf, uint8_t len) {
    ++transfers_;
    bytesRead_ += len;
    I2cDeviceModel* d = find(addr7);
    Status f = injected(addr7);
    if (f == Status::Ok && !d) f = Status::BusNack;
    if (f == Status::Ok) {
      d->selectRegister(reg);
      for (uint8_t i = 0; i < len; ++i) buf[i] = d->readByte();
    }
    log(Transfer::Read, addr7, reg, len, f, (f == Status::Ok && len) ? buf[0] : 0);
    return f;
  }

  /// Register write: selects reg, then writes len bytes (len = 0 only selects the register).
  Status write(uint8_t addr7, uint8_t reg, const uint8_t* buf, uint8_t len) {
    ++transfers_;
    bytesWritten_ += len;
    I2cDeviceModel* d = find(addr7);
    Status f = injected(addr7);
    if (f == Status::Ok && !d) f = Status::BusNack;
    if (f == Status::Ok) {
      d->selectRegister(reg);
      for (uint8_t i = 0; i < len; ++i) d->writeByte(buf[i]);
    }
    log(Transfer::Write, addr7, reg, len, f, len ? buf[0] : 0);
    return f;
  }

  /// Read without selecting a register first (continues from the device's current pointer), as
  /// a bare Wire.requestFrom() does.
  Status readCurrent(uint8_t addr7, uint8_t* buf, uint8_t len) {
    ++transfers_;
    bytesRead_ += len;
    I2cDeviceModel* d = find(addr7);
    Status f = injected(addr7);
    if (f == Status::Ok && !d) f = Status::BusNack;
    if (f == Status::Ok)
      for (uint8_t i = 0; i < len; ++i) buf[i] = d->readByte();
    log(Transfer::ReadCurrent, addr7, 0, len, f, (f == Status::Ok && len) ? buf[0] : 0);
    return f;
  }

  /// Address-only transaction (what an I2C scanner sends): Ok when a device acknowledges.
  Status probe(uint8_t addr7) {
    ++transfers_;
    Status f = injected(addr7);
    if (f == Status::Ok && !find(addr7)) f = Status::BusNack;
    log(Transfer::Probe, addr7, 0, 0, f, 0);
    return f;
  }

  uint32_t transfers() const { return transfers_; }
  uint32_t bytesRead() const { return bytesRead_; }
  uint32_t bytesWritten() const { return bytesWritten_; }
  /// Transfers that ended in a status other than Ok.
  uint32_t failedTransfers() const { return failed_; }

  /// One entry of the transfer log.
  struct Transfer {
    enum Kind : uint8_t { Read, Write, ReadCurrent, Probe };
    Kind kind;
    uint8_t addr7;
    uint8_t reg;    ///< 0 for ReadCurrent and Probe
    uint8_t len;
    Status status;
    uint8_t first;  ///< first data byte moved (0 if none)
  };
  static const uint8_t kLogSize = 32;
  /// The last min(transfers, kLogSize) transfers; logAt(0) is the oldest kept.
  uint8_t logSize() const { return logCount_; }
  const Transfer& logAt(uint8_t i) const { return log_[uint8_t((logHead_ + i) % kLogSize)]; }
  const Transfer& lastTransfer() const { return logAt(uint8_t(logCount_ - 1)); }
  void clearLog() {
    logHead_ = 0;
    logCount_ = 0;
  }

 private:
  struct AddrFault {
    uint8_t addr7 = 0;
    bool used = false;
    bool forever = false;
    uint16_t count = 0;
    Status status = Status::BusNack;
  };

  I2cDeviceModel* find(uint8_t addr7) const {
    for (uint8_t i = 0; i < kMaxDevices; ++i)
      if (devs_[i] && addrs_[i] == addr7) return devs_[i];
    return nullptr;
  }
  void setAddrFault(uint8_t addr7, uint16_t n, Status s, bool forever) {
    uint8_t slot = kMaxDevices;
    for (uint8_t i = 0; i < kMaxDevices && slot == kMaxDevices; ++i)
      if (addrFaults_[i].used && addrFaults_[i].addr7 == addr7) slot = i;
    for (uint8_t i = 0; i < kMaxDevices && slot == kMaxDevices; ++i)
      if (!addrFaults_[i].used) slot = i;
    if (slot == kMaxDevices) {
      slot = nextAddrFault_;
      nextAddrFault_ = uint8_t((nextAddrFault_ + 1) % kMaxDevices);
    }
    AddrFault& a = addrFaults_[slot];
    a.addr7 = addr7;
    a.used = true;
    a.forever = forever;
    a.count = n;
    a.status = s;
  }
  Status injected(uint8_t addr7) {
    if (stuck_) return Status::BusTimeout;
    if (failForever_) return failStatus_;
    if (failCount_ > 0) {
      --failCount_;
      return failStatus_;
    }
    for (uint8_t i = 0; i < kMaxDevices; ++i) {
      AddrFault& a = addrFaults_[i];
      if (!a.used || a.addr7 != addr7) continue;
      if (a.forever) return a.status;
      if (a.count > 0) {
        --a.count;
        return a.status;
      }
    }
    return Status::Ok;
  }
  void log(Transfer::Kind kind, uint8_t addr7, uint8_t reg, uint8_t len, Status s, uint8_t first) {
    if (s != Status::Ok) ++failed_;
    Transfer t;
    t.kind = kind;
    t.addr7 = addr7;
    t.reg = reg;
    t.len = len;
    t.status = s;
    t.first = first;
    log_[uint8_t((logHead_ + logCount_) % kLogSize)] = t;
    if (logCount_ < kLogSize)
      ++logCount_;
    else
      logHead_ = uint8_t((logHead_ + 1) % kLogSize);
  }

  I2cDeviceModel* devs_[kMaxDevices] = {};
  uint8_t addrs_[kMaxDevices] = {};
  uint16_t failCount_ = 0;
  Status failStatus_ = Status::BusNack;
  bool failForever_ = false;
  bool stuck_ = false;
  AddrFault addrFaults_[kMaxDevices];
  uint8_t nextAddrFault_ = 0;
  uint32_t transfers_ = 0, bytesRead_ = 0, bytesWritten_ = 0, failed_ = 0;
  Transfer log_[kLogSize] = {};
  uint8_t logHead_ = 0, logCount_ = 0;
};

}  // namespace fakes
}  // namespace encoderless

#endif  // ENCODERLESS_TEST_FAKE_I2C_BUS_H
