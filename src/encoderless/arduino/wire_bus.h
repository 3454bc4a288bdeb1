// I2cBus seam (core/seams.h) over Arduino's Wire. WireBusT<W> works with any class with the
// TwoWire API (tests pass a fake); WireBus is the Arduino one, over `Wire` by default.
//   - Transfers are split to fit Wire's buffer: reads in requestFrom() chunks of up to 32 bytes,
//     writes as register byte + up to 31 data bytes per transaction. The register is re-sent
//     for every chunk (right for FIFO_R_W / MEM_R_W streaming ports; see core/seams.h).
//   - endTransmission() codes: 2 (address NACK) and 3 (data NACK) -> BusNack, 5 -> BusTimeout,
//     1 and 4 -> BusError; a read that returns no bytes -> BusNack, too few -> BusError.
//   - Where the core has Wire.setWireTimeout() (AVR core >= 1.8.3; Debian's 1.8.7 has it but does
//     not define WIRE_HAS_TIMEOUT, so the member is detected, not the macro) begin() arms it with
//     reset-on-timeout, so a stuck bus ends in BusTimeout instead of hanging the robot.
#ifndef ENCODERLESS_ARDUINO_WIRE_BUS_H
#define ENCODERLESS_ARDUINO_WIRE_BUS_H

#include <stdint.h>

#include "../core/status.h"

namespace encoderless {
namespace detail {

template <typename T>
T& declRef();

template <bool B>
struct BoolTag {};

/// value is 1 when W has setWireTimeout(uint32_t, bool), getWireTimeoutFlag() and
/// clearWireTimeoutFlag() (C++11 member detection; AVR has no <type_traits>).
template <typename W>
struct HasWireTimeout {
  template <typename U>
  static char test(decltype(declRef<U>().setWireTimeout(uint32_t(0), true), declRef<U>().getWireTimeoutFlag(),
                            declRef<U>().clearWireTimeoutFlag(), 0)*);
  template <typename U>
  static long test(...);
  enum { value = sizeof(test<W>(nullptr)) == 1 };
};

template <typename W>
inline void wireSetTimeout(W& w, uint32_t us, BoolTag<true>) {
  w.setWireTimeout(us, true);
}
template <typename W>
inline void wireSetTimeout(W&, uint32_t, BoolTag<false>) {}
template <typename W>
inline bool wireTimedOut(W& w, BoolTag<true>) {
  return w.getWireTimeoutFlag();
}
template <typename W>
inline bool wireTimedOut(W&, BoolTag<false>) {
  return false;
}
template <typename W>
inline void wireClearTimeout(W& w, BoolTag<true>) {
  w.clearWireTimeoutFlag();
}
template <typename W>
inline void wireClearTimeout(W&, BoolTag<false>) {}

}  // namespace detail

/// Status for a TwoWire::endTransmission() return code (0 success, 1 too long, 2 address NACK,
/// 3 data NACK, 4 other error, 5 timeout).
inline Status wireEndStatus(uint8_t code) {
  switch (code) {
    case 0: return Status::Ok;
    case 2:
    case 3: return Status::BusNack;
    case 5: return Status::BusTimeout;
    default: return Status::BusError;
  }
}

template <typename WireT, uint8_t kBufferLength = 32>
class WireBusT {
  static_assert(kBufferLength >= 2, "Wire buffer must hold a register byte and a data byte");
  typedef detail::BoolTag<detail::HasWireTimeout<WireT>::value != 0> TimeoutTag;

 public:
  static constexpr uint32_t kDefaultTimeoutUs = 5000;
  static constexpr uint8_t kReadChunk = kBufferLength;
  static constexpr uint8_t kWriteChunk = kBufferLength - 1;

  constexpr explicit WireBusT(WireT& wire) : wire_(wire) {}

  /// Starts Wire as bus master at clockHz (400 kHz for the MPU6050) and arms the bus timeout
  /// (µs, reset on timeout) where the core supports it. Blocks on nothing.
  void begin(uint32_t clockHz = 400000ul, uint32_t timeoutUs = kDefaultTimeoutUs) {
    wire_.begin();
    wire_.setClock(clockHz);
    setTimeoutUs(timeoutUs);
  }

  /// Bus timeout in µs (0 disables it); no effect on cores without setWireTimeout().
  void setTimeoutUs(uint32_t timeoutUs) { detail::wireSetTimeout(wire_, timeoutUs, TimeoutTag()); }

  /// True when the core's Wire can time out (setWireTimeout() exists).
  static constexpr bool hasTimeout() { return detail::HasWireTimeout<WireT>::value != 0; }

  /// Reads len bytes starting at register reg of device addr7 (register write, repeated start,
  /// requestFrom per chunk). len = 0 only selects the register (a presence probe).
  /// Returns Ok, BusNack, BusTimeout or BusError; buf is partly written on failure.
  Status read(uint8_t addr7, uint8_t reg, uint8_t* buf, uint8_t len) {
    detail::wireClearTimeout(wire_, TimeoutTag());
    for (;;) {
      const uint8_t n = len < kReadChunk ? len : kReadChunk;
      const Status s = transmit(addr7, reg, buf, 0, n == 0);
      if (s != Status::Ok || n == 0) return s;
      wire_.requestFrom(addr7, n);
      uint8_t i = 0;
      // read() says -1 past what requestFrom() received: no count or available() needed.
      for (int c; i < n && (c = wire_.read()) >= 0;) buf[i++] = uint8_t(c);
      if (i < n) return fail(timedOut() ? Status::BusTimeout : (i == 0 ? Status::BusNack : Status::BusError));
      buf += n;
      len = uint8_t(len - n);
      if (len == 0) return Status::Ok;
    }
  }

  /// Writes len bytes to register reg of device addr7, register byte + up to 31 data bytes per
  /// transaction. Returns Ok, BusNack, BusTimeout or BusError (chunks before the failure were written).
  Status write(uint8_t addr7, uint8_t reg, const uint8_t* buf, uint8_t len) {
    detail::wireClearTimeout(wire_, TimeoutTag());
    for (;;) {
      const uint8_t n = len < kWriteChunk ? len : kWriteChunk;
      const Status s = transmit(addr7, reg, buf, n, true);
      if (s != Status::Ok) return s;
      buf += n;
      len = uint8_t(len - n);
      if (len == 0) return Status::Ok;
    }
  }

  /// Failed transfers since start-up (wraps at 65535).
  uint16_t failures() const { return failures_; }
  WireT& wire() { return wire_; }

 private:
  // One transaction: the register byte, then n data bytes; a repeated start instead of a stop
  // when stop is false (a read follows).
  Status transmit(uint8_t addr7, uint8_t reg, const uint8_t* data, uint8_t n, bool stop) {
    wire_.beginTransmission(addr7);
    wire_.write(reg);
    for (uint8_t i = 0; i < n; ++i) wire_.write(data[i]);
    return fail(endStatus(wire_.endTransmission(uint8_t(stop ? 1 : 0))));
  }
  Status endStatus(uint8_t code) {
    const Status s = wireEndStatus(code);
    return (s != Status::Ok && timedOut()) ? Status::BusTimeout : s;
  }
  bool timedOut() { return detail::wireTimedOut(wire_, TimeoutTag()); }
  Status fail(Status s) {
    if (s != Status::Ok) ++failures_;
    return s;
  }

  WireT& wire_;
  uint16_t failures_ = 0;
};

}  // namespace encoderless

#if defined(ARDUINO)
#include <Wire.h>

#if defined(BUFFER_LENGTH)
#define ENCODERLESS_WIRE_BUFFER_LENGTH BUFFER_LENGTH
#elif defined(WIRE_BUFFER_LENGTH)
#define ENCODERLESS_WIRE_BUFFER_LENGTH WIRE_BUFFER_LENGTH
#elif defined(I2C_BUFFER_LENGTH)
#define ENCODERLESS_WIRE_BUFFER_LENGTH I2C_BUFFER_LENGTH
#else
#define ENCODERLESS_WIRE_BUFFER_LENGTH 32
#endif

namespace encoderless {

/// Wire's buffer size on this core (BUFFER_LENGTH on AVR), capped at 255.
constexpr uint8_t kWireBufferLength =
    (ENCODERLESS_WIRE_BUFFER_LENGTH) > 255 ? 255 : uint8_t(ENCODERLESS_WIRE_BUFFER_LENGTH);

/// The I2C bus seam over Arduino's Wire: `WireBus bus; bus.begin();` (400 kHz, 5 ms timeout).
class WireBus : public WireBusT<TwoWire, kWireBufferLength> {
 public:
  constexpr explicit WireBus(TwoWire& wire = Wire) : WireBusT<TwoWire, kWireBufferLength>(wire) {}
};

}  // namespace encoderless
#endif  // ARDUINO

#endif  // ENCODERLESS_ARDUINO_WIRE_BUS_H
