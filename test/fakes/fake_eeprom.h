// Storage seam fake: an EEPROM as a byte array (erased = 0xFF) that behaves like the
// EepromStorage adapter (a write of the byte already there is free) and can simulate a power cut:
// after cutPowerAfter(n), the next n physical writes land and every later one is lost and
// reported (write() returns false), until restorePower(). Counts physical writes per address.
#ifndef ENCODERLESS_TEST_FAKE_EEPROM_H
#define ENCODERLESS_TEST_FAKE_EEPROM_H

#include <stdint.h>

#include <vector>

namespace encoderless {
namespace fakes {

class FakeEeprom {
 public:
  explicit FakeEeprom(uint16_t size = 1024) : data_(size, 0xFF), wear_(size, 0) {}

  // The Storage seam.
  uint16_t size() const { return uint16_t(data_.size()); }
  uint8_t read(uint16_t addr) const { return addr < size() ? data_[addr] : uint8_t(0xFF); }
  bool write(uint16_t addr, uint8_t value) {
    if (addr >= size()) return false;
    if (data_[addr] == value) return true;  // unchanged bytes are not written (as the adapter)
    if (powerOff_ || (cutArmed_ && budget_ == 0)) {
      if (!powerOff_ && tear_) data_[addr] = 0xFF;  // the interrupted byte was erased, not written
      powerOff_ = true;
      ++lost_;
      return false;
    }
    if (cutArmed_) --budget_;
    data_[addr] = value;
    ++wear_[addr];
    ++writes_;
    return true;
  }

  /// Power fails after n more physical writes: later writes are lost. With tear, the first lost
  /// byte is left erased (0xFF), as when power goes during an AVR erase-then-write cycle.
  void cutPowerAfter(uint32_t n, bool tear = false) {
    cutArmed_ = true;
    budget_ = n;
    tear_ = tear;
    powerOff_ = false;
    lost_ = 0;
  }
  /// Power is back (a reboot): writes work again; the contents are what survived.
  void restorePower() {
    cutArmed_ = false;
    powerOff_ = false;
  }
  bool powerLost() const { return powerOff_; }
  /// Writes lost to the power cut since it was armed.
  uint32_t lostWrites() const { return lost_; }
  /// Physical writes at one address, and in total (wear).
  uint32_t writeCount(uint16_t addr) const { return addr < size() ? wear_[addr] : 0; }
  uint32_t totalWrites() const { return writes_; }

  /// Direct access for tests (no wear, no power-cut rules).
  void fill(uint8_t v) {
    for (uint8_t& b : data_) b = v;
  }
  uint8_t* data() { return data_.data(); }
  const std::vector<uint8_t>& bytes() const { return data_; }

 private:
  std::vector<uint8_t> data_;
  std::vector<uint32_t> wear_;
  bool cutArmed_ = false, powerOff_ = false, tear_ = false;
  uint32_t budget_ = 0, lost_ = 0, writes_ = 0;
};

}  // namespace fakes
}  // namespace encoderless

#endif  // ENCODERLESS_TEST_FAKE_EEPROM_H
