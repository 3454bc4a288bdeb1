// Table-free CRCs for stored records (no lookup table, so no flash or RAM cost beyond the code).
// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor ("123456789" -> 0x29B1).
// CRC-32 (IEEE 802.3, zlib): reflected poly 0xEDB88320, init and final xor 0xFFFFFFFF
// ("123456789" -> 0xCBF43926). Both can be computed in pieces: pass the previous result back in.
#ifndef ENCODERLESS_CORE_CRC_H
#define ENCODERLESS_CORE_CRC_H

#include <stddef.h>
#include <stdint.h>

namespace encoderless {

constexpr uint16_t kCrc16Init = 0xFFFFu;

/// One byte into a running CRC-16/CCITT-FALSE.
inline uint16_t crc16CcittUpdate(uint16_t crc, uint8_t byte) {
  crc = uint16_t(crc ^ (uint16_t(byte) << 8));
  for (uint8_t i = 0; i < 8; ++i) crc = (crc & 0x8000u) ? uint16_t((crc << 1) ^ 0x1021u) : uint16_t(crc << 1);
  return crc;
}

/// CRC-16/CCITT-FALSE of data[0..len-1]; continue a previous block by passing its result as crc.
inline uint16_t crc16Ccitt(const void* data, size_t len, uint16_t crc = kCrc16Init) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < len; ++i) crc = crc16CcittUpdate(crc, p[i]);
  return crc;
}

/// CRC-32 of data[0..len-1]; continue a previous block by passing its result as crc (0 to start).
inline uint32_t crc32(const void* data, size_t len, uint32_t crc = 0) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  crc = ~crc;
  for (size_t i = 0; i < len; ++i) {
    crc ^= p[i];
    for (uint8_t k = 0; k < 8; ++k) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320ul : (crc >> 1);
  }
  return ~crc;
}

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_CRC_H
