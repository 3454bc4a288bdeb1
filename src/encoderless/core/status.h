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
  // One name per code in numeric order, empty for the unused numbers; a new code appends its name
  // here. (A switch would become a table of 44 pointers in RAM on AVR.)
  const uint8_t i = uint8_t(s);
  const FlashStr name = i > uint8_t(Status::WriteFailed) ? nullptr : packedFlashString(ENCODERLESS_FSTR(
      "ok\0busy\0timeout\0invalid argument\0not started\0aborted\0no data\0"                      //  0-6
      "\0\0\0"                                                                                   //  7-9
      "bus nack\0bus timeout\0bus error\0no device at address\0wrong device identity\0"          // 10-14
      "device reset, re-initialised\0fifo overflow\0verify failed\0"                            // 15-17
      "\0\0"                                                                                     // 18-19
      "out of range\0too close\0sensor absent or shorted\0not enough data\0outliers\0"          // 20-24
      "\0\0\0\0\0"                                                                               // 25-29
      "robot moved\0no wall\0no motion\0stalled\0no sustained oscillation\0saturated\0"        // 30-35
      "queue full\0"                                                                             // 36
      "\0\0\0"                                                                                   // 37-39
      "empty\0corrupt\0old version\0write failed"),                                             // 40-43
      i);
  return name != nullptr ? name : ENCODERLESS_FSTR("unknown");
}

/// True for Ok only.
inline bool isOk(Status s) { return s == Status::Ok; }

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_STATUS_H
