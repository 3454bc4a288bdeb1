// Native EEPROM with the AVR EEPROM library's API (read, write, update, get, put, length,
// operator[] with a byte reference, begin()/end() iteration) over sim::Board::eeprom(). A byte
// write costs 3.4 ms of simulated time (the AVR datasheet's 3.3 ms programming time); update()
// and put() write only bytes that change; reads are free. Addresses wrap at length(), as the
// address register does.
#ifndef ARDUINO_SIM_EEPROM_H
#define ARDUINO_SIM_EEPROM_H

#include "Arduino.h"

namespace arduino_sim {
uint8_t eepromRead(int idx);
void eepromWrite(int idx, uint8_t v);
uint16_t eepromLength();
}  // namespace arduino_sim

/// One EEPROM byte: reads and assignments go to the simulated EEPROM.
class EERef {
 public:
  EERef(int idx) : index(idx) {}  // implicit, as the AVR library allows `EERef r = 5;`
  uint8_t operator*() const { return arduino_sim::eepromRead(index); }
  operator uint8_t() const { return arduino_sim::eepromRead(index); }
  EERef& operator=(uint8_t v) {
    arduino_sim::eepromWrite(index, v);
    return *this;
  }
  EERef& operator=(const EERef& other) { return *this = uint8_t(other); }
  /// Writes only when the stored byte differs.
  EERef& update(uint8_t v) {
    if (uint8_t(*this) != v) *this = v;
    return *this;
  }
  EERef& operator+=(uint8_t v) { return *this = uint8_t(uint8_t(*this) + v); }
  EERef& operator-=(uint8_t v) { return *this = uint8_t(uint8_t(*this) - v); }
  EERef& operator&=(uint8_t v) { return *this = uint8_t(uint8_t(*this) & v); }
  EERef& operator|=(uint8_t v) { return *this = uint8_t(uint8_t(*this) | v); }
  EERef& operator^=(uint8_t v) { return *this = uint8_t(uint8_t(*this) ^ v); }
  EERef& operator++() { return *this += 1; }
  EERef& operator--() { return *this -= 1; }
  uint8_t operator++(int) {
    const uint8_t old = *this;
    *this += 1;
    return old;
  }
  uint8_t operator--(int) {
    const uint8_t old = *this;
    *this -= 1;
    return old;
  }
  int index;
};

/// An EEPROM address usable as an iterator (for (EERef r : EEPROM) ...).
class EEPtr {
 public:
  EEPtr(int idx) : index(idx) {}
  operator int() const { return index; }
  bool operator!=(const EEPtr& other) const { return index != other.index; }
  EERef operator*() const { return EERef(index); }
  EEPtr& operator++() {
    ++index;
    return *this;
  }
  EEPtr& operator--() {
    --index;
    return *this;
  }
  EEPtr operator++(int) { return EEPtr(index++); }
  EEPtr operator--(int) { return EEPtr(index--); }
  int index;
};

class EEPROMClass {
 public:
  EERef operator[](int idx) { return EERef(idx); }
  uint8_t read(int idx) { return arduino_sim::eepromRead(idx); }
  void write(int idx, uint8_t v) { arduino_sim::eepromWrite(idx, v); }
  void update(int idx, uint8_t v) { EERef(idx).update(v); }
  uint16_t length() { return arduino_sim::eepromLength(); }
  EEPtr begin() { return EEPtr(0); }
  EEPtr end() { return EEPtr(length()); }
  /// Copies sizeof(T) bytes from address idx into t.
  template <typename T>
  T& get(int idx, T& t) {
    uint8_t* bytes = reinterpret_cast<uint8_t*>(&t);
    for (size_t i = 0; i < sizeof(T); ++i) bytes[i] = read(idx + int(i));
    return t;
  }
  /// Stores t at address idx, writing only the bytes that change.
  template <typename T>
  const T& put(int idx, const T& t) {
    const uint8_t* bytes = reinterpret_cast<const uint8_t*>(&t);
    for (size_t i = 0; i < sizeof(T); ++i) update(idx + int(i), bytes[i]);
    return t;
  }
};

extern EEPROMClass EEPROM;

#endif  // ARDUINO_SIM_EEPROM_H
