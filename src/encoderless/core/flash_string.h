// Strings that live in flash on AVR (so status names and report labels cost no RAM) and are
// plain `const char*` on the host. `FlashStr` prints with Arduino's Print (it is the same type as
// the F() macro yields) and with the native simulator's Serial.
#ifndef ENCODERLESS_CORE_FLASH_STRING_H
#define ENCODERLESS_CORE_FLASH_STRING_H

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

#endif  // ENCODERLESS_CORE_FLASH_STRING_H
