// AnalogInput seam fake: a settable raw value, or a scripted sequence read one value per
// conversion (the last value repeats, or the script loops).
#ifndef ENCODERLESS_TEST_FAKE_ANALOG_H
#define ENCODERLESS_TEST_FAKE_ANALOG_H

#include <stddef.h>
#include <stdint.h>

#include <vector>

namespace encoderless {
namespace fakes {

class FakeAnalog {
 public:
  explicit FakeAnalog(float referenceVolts = 5.0f, uint16_t maxRaw = 1023)
      : maxRaw_(maxRaw), referenceVolts_(referenceVolts) {}

  // The AnalogInput seam.
  uint16_t readRaw() {
    ++reads_;
    if (script_.empty()) return raw_;
    const uint16_t v = script_[pos_];
    if (pos_ + 1 < script_.size())
      ++pos_;
    else if (loop_)
      pos_ = 0;
    return v;
  }
  uint16_t maxRaw() const { return maxRaw_; }
  float referenceVolts() const { return referenceVolts_; }

  /// Fixed reading from now on (clears any script); clamped to maxRaw().
  void setRaw(uint16_t raw) {
    script_.clear();
    raw_ = raw > maxRaw_ ? maxRaw_ : raw;
  }
  /// Fixed reading for a voltage (rounded to the nearest count, clamped to 0..maxRaw()).
  void setVolts(float volts) {
    float c = volts * (float(maxRaw_) + 1.0f) / referenceVolts_ + 0.5f;
    if (c < 0.0f) c = 0.0f;
    setRaw(c > float(maxRaw_) ? maxRaw_ : uint16_t(c));
  }
  /// Readings in order, one per readRaw(); afterwards the last repeats, or the script restarts.
  void setScript(const std::vector<uint16_t>& values, bool loop = false) {
    script_ = values;
    for (uint16_t& v : script_)
      if (v > maxRaw_) v = maxRaw_;
    pos_ = 0;
    loop_ = loop;
  }
  void setReferenceVolts(float v) { referenceVolts_ = v; }
  uint32_t reads() const { return reads_; }

 private:
  uint16_t maxRaw_;
  float referenceVolts_;
  uint16_t raw_ = 0;
  std::vector<uint16_t> script_;
  size_t pos_ = 0;
  bool loop_ = false;
  uint32_t reads_ = 0;
};

}  // namespace fakes
}  // namespace encoderless

#endif  // ENCODERLESS_TEST_FAKE_ANALOG_H
