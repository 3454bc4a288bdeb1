// Storage seam (core/seams.h) over EEPROM. EepromStorageT<E> works with any class with the AVR
// EEPROMClass API (read(idx), write(idx, v), length()); EepromStorage is the Arduino one over
// `EEPROM`. Only bytes that change are written (read-compare-write), which saves wear (an AVR
// EEPROM cell lasts about 100 000 writes) and 3.3 ms per unchanged byte; every write is read back.
// (ESP32/RP2040 EEPROM emulations also need EEPROM.begin(size) and commit(): not handled here.)
#ifndef ENCODERLESS_ARDUINO_EEPROM_STORAGE_H
#define ENCODERLESS_ARDUINO_EEPROM_STORAGE_H

#include <stdint.h>

namespace encoderless {

template <typename EepromT>
class EepromStorageT {
 public:
  constexpr explicit EepromStorageT(EepromT& eeprom) : eeprom_(&eeprom) {}

  /// Bytes available.
  uint16_t size() const { return uint16_t(eeprom_->length()); }
  /// The byte at addr; 0xFF (erased) past the end.
  uint8_t read(uint16_t addr) const { return addr < size() ? uint8_t(eeprom_->read(int(addr))) : uint8_t(0xFF); }
  /// Stores value at addr unless it is already there (blocks ~3.3 ms per changed byte on AVR).
  /// False past the end or when the byte does not read back.
  bool write(uint16_t addr, uint8_t value) {
    if (addr >= size()) return false;
    if (uint8_t(eeprom_->read(int(addr))) == value) return true;
    eeprom_->write(int(addr), value);
    ++bytesWritten_;
    return uint8_t(eeprom_->read(int(addr))) == value;
  }
  /// Bytes physically written since start-up (unchanged bytes are not counted).
  uint32_t bytesWritten() const { return bytesWritten_; }

 private:
  EepromT* eeprom_;
  uint32_t bytesWritten_ = 0;
};

}  // namespace encoderless

#if defined(ARDUINO)
#include <EEPROM.h>

namespace encoderless {

/// The storage seam over the board's EEPROM.
class EepromStorage : public EepromStorageT<EEPROMClass> {
 public:
  EepromStorage() : EepromStorageT<EEPROMClass>(EEPROM) {}
};

}  // namespace encoderless
#endif  // ARDUINO

#endif  // ENCODERLESS_ARDUINO_EEPROM_STORAGE_H
