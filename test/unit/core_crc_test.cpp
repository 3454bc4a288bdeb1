#include <doctest/doctest.h>
#include <stdint.h>
#include <string.h>

#include "encoderless/core/crc.h"

using namespace encoderless;

TEST_CASE("CRC check values of the catalogue") {
  const char* s = "123456789";
  CHECK(crc16Ccitt(s, 9) == 0x29B1u);   // CRC-16/CCITT-FALSE
  CHECK(crc32(s, 9) == 0xCBF43926ul);    // CRC-32/ISO-HDLC (zlib)
  CHECK(crc16Ccitt(s, 0) == 0xFFFFu);
  CHECK(crc32(s, 0) == 0u);
}

TEST_CASE("CRCs computed in pieces equal the whole") {
  uint8_t data[200];
  for (int i = 0; i < 200; ++i) data[i] = uint8_t(i * 37 + 11);
  for (size_t cut = 0; cut <= 200; cut += 13) {
    CHECK(crc16Ccitt(data + cut, 200 - cut, crc16Ccitt(data, cut)) == crc16Ccitt(data, 200));
    CHECK(crc32(data + cut, 200 - cut, crc32(data, cut)) == crc32(data, 200));
  }
  uint16_t c = kCrc16Init;
  for (int i = 0; i < 200; ++i) c = crc16CcittUpdate(c, data[i]);
  CHECK(c == crc16Ccitt(data, 200));
}

TEST_CASE("every single-bit error and every two-byte swap is detected") {
  uint8_t rec[64];
  for (int i = 0; i < 64; ++i) rec[i] = uint8_t(i ^ 0x5A);
  const uint16_t c16 = crc16Ccitt(rec, sizeof rec);
  const uint32_t c32 = crc32(rec, sizeof rec);
  for (int bit = 0; bit < 64 * 8; ++bit) {
    rec[bit / 8] ^= uint8_t(1u << (bit % 8));
    CHECK(crc16Ccitt(rec, sizeof rec) != c16);
    CHECK(crc32(rec, sizeof rec) != c32);
    rec[bit / 8] ^= uint8_t(1u << (bit % 8));
  }
  for (int i = 0; i + 1 < 64; ++i) {
    uint8_t t = rec[i];
    rec[i] = rec[i + 1];
    rec[i + 1] = t;
    CHECK(crc16Ccitt(rec, sizeof rec) != c16);
    rec[i + 1] = rec[i];
    rec[i] = t;
  }
  // An erased record (all 0xFF) does not carry a valid CRC of itself by accident.
  uint8_t erased[64];
  memset(erased, 0xFF, sizeof erased);
  CHECK(crc16Ccitt(erased, 62) != uint16_t(0xFFFF));
}
