// DMP firmware images: which firmware, where it starts, its packet size, how to read an image that
// lives in flash (PROGMEM) on AVR, and how to cut it into upload chunks. The InvenSense images are
// proprietary and are NOT part of this library: a user who has one passes a pointer and length.
#ifndef ENCODERLESS_IMU_DMP_IMAGE_H
#define ENCODERLESS_IMU_DMP_IMAGE_H

#include <stdint.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#endif

#include "../core/numeric.h"
#include "mpu6050_registers.h"

namespace encoderless {

/// The two MotionApps firmware families whose FIFO packets the driver parses.
enum class DmpFirmware : uint8_t {
  MotionApps20 = 0,  ///< 1929-byte image, start 0x0300, 42-byte packets, rate settable
  MotionApps612 = 1  ///< 3062-byte image, start 0x0400, 28-byte packets, 100 Hz fixed
};

/// Program start address for DMP_CFG_1/2.
constexpr uint16_t dmpStartAddress(DmpFirmware f) {
  return f == DmpFirmware::MotionApps20 ? mpu6050::kDmpStartMotionApps20 : mpu6050::kDmpStartMotionApps612;
}
/// FIFO packet size, bytes.
constexpr uint8_t dmpPacketSize(DmpFirmware f) {
  return f == DmpFirmware::MotionApps20 ? mpu6050::kDmpPacketSize20 : mpu6050::kDmpPacketSize612;
}

/// Byte i of an image: from flash with pgm_read_byte on AVR (the image must be PROGMEM and in the
/// first 64 KB of flash, where avr-gcc puts PROGMEM data), a plain read elsewhere.
inline uint8_t dmpImageByte(const uint8_t* image, uint16_t i) {
#if defined(__AVR__)
  return pgm_read_byte(image + i);
#else
  return image[i];
#endif
}

/// Length of the upload chunk starting at image offset pos: at most kDmpChunkSize (16) bytes,
/// never crossing a 256-byte memory bank, never past the end. 0 when pos >= length.
constexpr uint8_t dmpChunkLength(uint16_t pos, uint16_t length) {
  return pos >= length ? uint8_t(0)
                       : uint8_t(minOf<uint16_t>(minOf<uint16_t>(mpu6050::kDmpChunkSize, uint16_t(length - pos)),
                                                 uint16_t(mpu6050::kDmpBankSize - (pos & 0xFF))));
}

}  // namespace encoderless

#endif  // ENCODERLESS_IMU_DMP_IMAGE_H
