#include "pin_map.h"

namespace firmware {

namespace {

// One entry per Arduino pin: port letter and bit, written as "E0" etc.
const char* const kUnoPins[] = {
    "D0", "D1", "D2", "D3", "D4", "D5", "D6", "D7",  // D0..D7
    "B0", "B1", "B2", "B3", "B4", "B5",              // D8..D13
    "C0", "C1", "C2", "C3", "C4", "C5",              // A0..A5 (D14..D19)
};

const char* const kMegaPins[] = {
    "E0", "E1", "E4", "E5", "G5", "E3", "H3", "H4", "H5", "H6",  // 0..9
    "B4", "B5", "B6", "B7", "J1", "J0", "H1", "H0", "D3", "D2",  // 10..19
    "D1", "D0", "A0", "A1", "A2", "A3", "A4", "A5", "A6", "A7",  // 20..29
    "C7", "C6", "C5", "C4", "C3", "C2", "C1", "C0", "D7", "G2",  // 30..39
    "G1", "G0", "L7", "L6", "L5", "L4", "L3", "L2", "L1", "L0",  // 40..49
    "B3", "B2", "B1", "B0", "F0", "F1", "F2", "F3", "F4", "F5",  // 50..59 (A0 = 54)
    "F6", "F7", "K0", "K1", "K2", "K3", "K4", "K5", "K6", "K7",  // 60..69 (A8 = 62)
};

template <size_t N>
AvrPin lookup(const char* const (&table)[N], uint8_t pin) {
  AvrPin p;
  if (pin >= N) return p;
  p.port = table[pin][0];
  p.bit = uint8_t(table[pin][1] - '0');
  return p;
}

}  // namespace

AvrPin avrPin(BoardKind board, uint8_t pin) {
  return board == BoardKind::Uno ? lookup(kUnoPins, pin) : lookup(kMegaPins, pin);
}

const char* mcuName(BoardKind board) { return board == BoardKind::Uno ? "atmega328p" : "atmega2560"; }
const char* boardName(BoardKind board) { return board == BoardKind::Uno ? "uno" : "mega"; }

bool parseBoard(const std::string& s, BoardKind* out) {
  if (s == "uno" || s == "atmega328p") {
    *out = BoardKind::Uno;
    return true;
  }
  if (s == "mega" || s == "mega2560" || s == "atmega2560") {
    *out = BoardKind::Mega;
    return true;
  }
  return false;
}

}  // namespace firmware
