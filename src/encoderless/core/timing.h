// Wrap-safe time arithmetic on uint32_t microsecond stamps. micros() wraps every 71.6 minutes;
// differences taken as uint32_t(now - then) stay correct across the wrap for intervals < 35 min.
#ifndef ENCODERLESS_CORE_TIMING_H
#define ENCODERLESS_CORE_TIMING_H

#include <stdint.h>

namespace encoderless {

/// Microseconds from `then` to `now`, correct across the uint32_t wrap.
__attribute__((always_inline)) constexpr uint32_t elapsedUs(uint32_t now, uint32_t then) { return uint32_t(now - then); }

/// Seconds from `then` to `now` as float. (Out of line on AVR: a conversion and a multiplication
/// are ~30 bytes at every call.)
#if defined(__AVR__)
__attribute__((noinline))
#endif
constexpr float elapsedS(uint32_t now, uint32_t then) { return float(uint32_t(now - then)) * 1e-6f; }

/// True once `now` has reached or passed `deadline` (valid while they are < 35 min apart).
__attribute__((always_inline)) constexpr bool reached(uint32_t now, uint32_t deadline) { return int32_t(uint32_t(now - deadline)) >= 0; }

/// Seconds to whole microseconds (s >= 0).
constexpr uint32_t secondsToUs(float s) { return uint32_t(s * 1e6f + 0.5f); }

/// A deadline-based timer: start(now, duration), then expired(now).
class Deadline {
 public:
  void start(uint32_t nowUs, uint32_t durationUs) {
    start_ = nowUs;
    duration_ = durationUs;
    armed_ = true;
  }
  void cancel() { armed_ = false; }
  bool armed() const { return armed_; }
  /// True when armed and the duration has passed.
  bool expired(uint32_t nowUs) const { return armed_ && elapsedUs(nowUs, start_) >= duration_; }
  uint32_t elapsed(uint32_t nowUs) const { return elapsedUs(nowUs, start_); }

 private:
  uint32_t start_ = 0;
  uint32_t duration_ = 0;
  bool armed_ = false;
};

}  // namespace encoderless

#endif  // ENCODERLESS_CORE_TIMING_H
