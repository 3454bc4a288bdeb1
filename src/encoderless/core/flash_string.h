// Strings that live in flash on AVR (so status names and report labels cost no RAM) and are
// plain `const char*` on the host. `FlashStr` prints with Arduino's Print (it is the same type as
// the F() macro yields) and with the native simulator's Serial.
#ifndef ENCODERLESS_CORE_FLASH_STRING_H
#define ENCODERLESS_CORE_FLASH_STRING_H

#include <stdint.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
class __FlashStringHelper;
namespace encoderless {
typedef const __FlashStringHelper* FlashStr;
}  // namespace encoderless
/// A string literal stored in flash; usable only inside a function body.
#define ENCODERLESS_FSTR(s) (reinterpret_cast<::encoderless::FlashStr>(PSTR(s)))
#else
namespace encoderless {
typedef const char* FlashStr;
}  // namespace encoderless
#define ENCODERLESS_FSTR(s) (s)
#endif

namespace encoderless {
namespace detail {
inline char flashByte(const char* p) {
#if defined(__AVR__)
  return char(pgm_read_byte(p));
#else
  return *p;
#endif
}
}  // namespace detail

/// Entry i of a list of strings packed one after another, each ended by its NUL (a literal like
/// "ok\0busy\0"), or nullptr if that entry is empty. i must be below the number of entries. For
/// name lookups: a switch of returns would become a table of pointers that avr-gcc keeps in RAM.
inline FlashStr packedFlashString(FlashStr packed, uint8_t i) {
  const char* p = reinterpret_cast<const char*>(packed);
  for (; i > 0; --i)
    while (detail::flashByte(p++) != 0) {
    }
  return detail::flashByte(p) != 0 ? reinterpret_cast<FlashStr>(p) : nullptr;
}

/// A copy of an object kept in flash (a PROGMEM table row on AVR; a plain copy on the host, where
/// such tables are ordinary constants).
template <typename T>
inline void copyFromFlash(T& out, const T& inFlash) {
#if defined(__AVR__)
  memcpy_P(&out, &inFlash, sizeof out);
#else
  out = inFlash;
#endif
}

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_FLASH_STRING_H
