// Native TwoWire over sim::Board::i2c() (a FakeI2cBus holding the MPU6050 model), with the AVR
// Wire API and limits: 32-byte buffers (BUFFER_LENGTH), endTransmission() codes 0..5, repeated
// start, setWireTimeout() and its flag. A register read written the usual way,
//   beginTransmission(a); write(reg); endTransmission(false); requestFrom(a, n);
// becomes one FakeI2cBus::read(a, reg, buf, n); a write transaction (register byte + data) one
// FakeI2cBus::write(). Bus statuses map to codes as real Wire reports them: an absent device NACKs
// its address (2), an injected NACK on a present one is a data NACK (3), BusTimeout is 5 and raises
// the timeout flag, BusError 4. As on AVR, without setWireTimeout() there is no timeout: a stuck
// bus then hangs the sketch, which the runtime reports and stops on (arduino_sim::SketchHalted).
// Cost: 25 µs per byte at 400 kHz (9 bit times plus 2.5 µs of interrupt work), address byte
// included; 100 kHz until setClock(). With the compute model, each requestFrom() also costs the
// driver's work around a register read (arduino_sim::Costs::computeI2cReadUs).
#ifndef ARDUINO_SIM_WIRE_H
#define ARDUINO_SIM_WIRE_H

#include "Arduino.h"

#define BUFFER_LENGTH 32
#define WIRE_HAS_END 1
#define WIRE_HAS_TIMEOUT 1

class TwoWire : public Stream {
 public:
  void begin();
  void begin(uint8_t ownAddress);  // slave mode: not simulated (accepted, does nothing)
  void begin(int ownAddress) { begin(uint8_t(ownAddress)); }
  void end();
  void setClock(uint32_t hz);
  void setWireTimeout(uint32_t timeoutUs = 25000, bool resetWithTimeout = false);
  bool getWireTimeoutFlag();
  void clearWireTimeoutFlag();

  void beginTransmission(uint8_t address);
  void beginTransmission(int address) { beginTransmission(uint8_t(address)); }
  uint8_t endTransmission(uint8_t sendStop);
  uint8_t endTransmission() { return endTransmission(uint8_t(1)); }
  uint8_t requestFrom(uint8_t address, uint8_t quantity, uint32_t iaddress, uint8_t isize, uint8_t sendStop);
  uint8_t requestFrom(uint8_t address, uint8_t quantity, uint8_t sendStop) {
    return requestFrom(address, quantity, uint32_t(0), uint8_t(0), sendStop);
  }
  uint8_t requestFrom(uint8_t address, uint8_t quantity) { return requestFrom(address, quantity, uint8_t(1)); }
  uint8_t requestFrom(int address, int quantity) { return requestFrom(uint8_t(address), uint8_t(quantity), uint8_t(1)); }
  uint8_t requestFrom(int address, int quantity, int sendStop) {
    return requestFrom(uint8_t(address), uint8_t(quantity), uint8_t(sendStop));
  }

  size_t write(uint8_t data) override;
  size_t write(const uint8_t* data, size_t quantity) override;
  inline size_t write(unsigned long n) { return write(uint8_t(n)); }
  inline size_t write(long n) { return write(uint8_t(n)); }
  inline size_t write(unsigned int n) { return write(uint8_t(n)); }
  inline size_t write(int n) { return write(uint8_t(n)); }
  using Print::write;
  int available() override;
  int read() override;
  int peek() override;
  void flush() override {}
  void onReceive(void (*)(int)) {}
  void onRequest(void (*)(void)) {}

  // --- simulator side ---
  /// Back to power-up state (the runtime calls it when a run starts).
  void resetForRun();
  uint32_t clockHz() const { return clockHz_; }
  uint32_t timeoutUs() const { return timeoutUs_; }
  /// Simulated µs the bus was busy since the run started.
  uint64_t busyUs() const { return busyNs_ / 1000; }

 private:
  void flushPendingSelect();
  void spendBytes(size_t n);
  uint8_t codeFor(int status, uint8_t addr);  // status: encoderless::Status as int
  uint8_t tx_[BUFFER_LENGTH] = {};
  uint8_t txLen_ = 0, txAddr_ = 0;
  bool transmitting_ = false;
  uint8_t rx_[BUFFER_LENGTH] = {};
  uint8_t rxLen_ = 0, rxPos_ = 0;
  bool pending_ = false;  // a register select waiting for its repeated-start read
  uint8_t pendingAddr_ = 0, pendingReg_ = 0;
  uint32_t clockHz_ = 100000, timeoutUs_ = 0;
  bool timeoutFlag_ = false;
  uint64_t busyNs_ = 0;
};

extern TwoWire Wire;

#endif  // ARDUINO_SIM_WIRE_H
