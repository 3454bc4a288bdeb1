// Arduino pin numbers -> AVR port letter and bit, for the two boards the harness simulates. Taken
// from the variant tables of Debian's arduino-core-avr (variants/standard and variants/mega).
#ifndef ENCODERLESS_FIRMWARE_PIN_MAP_H
#define ENCODERLESS_FIRMWARE_PIN_MAP_H

#include <stdint.h>

#include <string>

namespace firmware {

enum class BoardKind { Uno, Mega };

struct AvrPin {
  char port = 0;   // 'A'..'L'; 0 when the board has no such pin
  uint8_t bit = 0;  // 0..7
  bool valid() const { return port != 0; }
};

/// Port and bit of digital pin `pin` (analog pins are their digital numbers: Uno A0 = 14,
/// Mega A0 = 54). Invalid AvrPin when the board has no such pin.
AvrPin avrPin(BoardKind board, uint8_t pin);

/// "atmega328p" or "atmega2560".
const char* mcuName(BoardKind board);
/// Parses "uno" / "mega" (also the MCU names); false if unknown.
bool parseBoard(const std::string& s, BoardKind* out);
/// Human name "uno" / "mega".
const char* boardName(BoardKind board);

}  // namespace firmware

#endif  // ENCODERLESS_FIRMWARE_PIN_MAP_H
