// One status type for the whole library: every call that can fail returns one, and every one has a
// readable name. Codes are grouped by the component that raises them; values are stable (stored in
// logs and the calibration report), so append new codes, never renumber.
#ifndef ENCODERLESS_CORE_STATUS_H
#define ENCODERLESS_CORE_STATUS_H

#include <stdint.h>

#include "flash_string.h"

namespace encoderless {

enum class Status : uint8_t {
  // general
  Ok = 0,           ///< done, value valid
  Busy = 1,         ///< a non-blocking procedure is still running; call update() again
  Timeout = 2,      ///< a bounded wait ran out
  InvalidArgument = 3,
  NotStarted = 4,   ///< begin()/start() was not called or failed
  Aborted = 5,      ///< stopped by the caller
  NoData = 6,       ///< nothing new yet (not an error)
  // bus / devices
  BusNack = 10,     ///< the device did not acknowledge (address or data)
  BusTimeout = 11,  ///< the bus was stuck (SDA/SCL held) and was reset
  BusError = 12,    ///< other bus failure (arbitration, short read)
  NoDevice = 13,    ///< nothing answers at the address
  WrongDevice = 14, ///< something answers, but its identity is not the expected chip
  DeviceReset = 15, ///< the device lost its configuration (reset or asleep) and was re-initialised
  FifoOverflow = 16,///< the sensor FIFO overflowed or lost alignment; it was reset
  VerifyFailed = 17,///< a written block did not read back identically
  // sensing
  OutOfRange = 20,  ///< beyond the sensor's range (IR: past 80 cm)
  TooClose = 21,    ///< inside the fold-back zone (IR: below about 8 cm)
  SensorAbsent = 22,///< reading pinned at a rail: unplugged or shorted
  NotEnoughData = 23,
  Outliers = 24,    ///< a fit was rejected because its residual is too large
  // motion / calibration
  Moved = 30,       ///< the robot moved while it had to be still
  NoWall = 31,      ///< no wall within the usable IR range
  NoMotion = 32,    ///< a motor was driven and no rotation was seen
  Stalled = 33,     ///< a commanded motion made no progress
  NoOscillation = 34,///< the auto-tuner found no sustained oscillation
  Saturated = 35,   ///< a request was beyond the calibrated range and was clamped
  QueueFull = 36,
  // storage
  Empty = 40,       ///< no record stored
  Corrupt = 41,     ///< a record is there but its CRC or size is wrong
  OldVersion = 42,  ///< a valid record of an older format
  WriteFailed = 43
};

/// Readable name of a status ("ok", "bus timeout", ...), stored in flash on AVR.
inline FlashStr toString(Status s) {
  switch (s) {
    case Status::Ok: return ENCODERLESS_FSTR("ok");
    case Status::Busy: return ENCODERLESS_FSTR("busy");
    case Status::Timeout: return ENCODERLESS_FSTR("timeout");
    case Status::InvalidArgument: return ENCODERLESS_FSTR("invalid argument");
    case Status::NotStarted: return ENCODERLESS_FSTR("not started");
    case Status::Aborted: return ENCODERLESS_FSTR("aborted");
    case Status::NoData: return ENCODERLESS_FSTR("no data");
    case Status::BusNack: return ENCODERLESS_FSTR("bus nack");
    case Status::BusTimeout: return ENCODERLESS_FSTR("bus timeout");
    case Status::BusError: return ENCODERLESS_FSTR("bus error");
    case Status::NoDevice: return ENCODERLESS_FSTR("no device at address");
    case Status::WrongDevice: return ENCODERLESS_FSTR("wrong device identity");
    case Status::DeviceReset: return ENCODERLESS_FSTR("device reset, re-initialised");
    case Status::FifoOverflow: return ENCODERLESS_FSTR("fifo overflow");
    case Status::VerifyFailed: return ENCODERLESS_FSTR("verify failed");
    case Status::OutOfRange: return ENCODERLESS_FSTR("out of range");
    case Status::TooClose: return ENCODERLESS_FSTR("too close");
    case Status::SensorAbsent: return ENCODERLESS_FSTR("sensor absent or shorted");
    case Status::NotEnoughData: return ENCODERLESS_FSTR("not enough data");
    case Status::Outliers: return ENCODERLESS_FSTR("outliers");
    case Status::Moved: return ENCODERLESS_FSTR("robot moved");
    case Status::NoWall: return ENCODERLESS_FSTR("no wall");
    case Status::NoMotion: return ENCODERLESS_FSTR("no motion");
    case Status::Stalled: return ENCODERLESS_FSTR("stalled");
    case Status::NoOscillation: return ENCODERLESS_FSTR("no sustained oscillation");
    case Status::Saturated: return ENCODERLESS_FSTR("saturated");
    case Status::QueueFull: return ENCODERLESS_FSTR("queue full");
    case Status::Empty: return ENCODERLESS_FSTR("empty");
    case Status::Corrupt: return ENCODERLESS_FSTR("corrupt");
    case Status::OldVersion: return ENCODERLESS_FSTR("old version");
    case Status::WriteFailed: return ENCODERLESS_FSTR("write failed");
  }
  return ENCODERLESS_FSTR("unknown");
}

/// True for Ok only.
inline bool isOk(Status s) { return s == Status::Ok; }

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_STATUS_H
