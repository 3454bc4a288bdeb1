// Clock seam fake: a settable, advancing micros() that can be put just before the uint32_t wrap.
// Optionally every micros() call advances time by a fixed step, so a polling loop terminates.
#ifndef ENCODERLESS_TEST_FAKE_CLOCK_H
#define ENCODERLESS_TEST_FAKE_CLOCK_H

#include <stdint.h>

namespace encoderless {
namespace fakes {

class FakeClock {
 public:
  explicit FakeClock(uint32_t startUs = 0, uint32_t stepPerReadUs = 0) : now_(startUs), step_(stepPerReadUs) {}

  /// The Clock seam: current time, then advance by the per-read step (if any). Wraps like micros().
  uint32_t micros() {
    const uint32_t t = now_;
    now_ += step_;
    ++reads_;
    return t;
  }
  /// Current time without advancing.
  uint32_t now() const { return now_; }
  void set(uint32_t us) { now_ = us; }
  void advance(uint32_t us) { now_ += us; }
  void setStepPerRead(uint32_t us) { step_ = us; }
  /// Number of micros() calls so far.
  uint32_t reads() const { return reads_; }

 private:
  uint32_t now_;
  uint32_t step_;
  uint32_t reads_ = 0;
};

}  // namespace fakes
}  // namespace encoderless

#endif  // ENCODERLESS_TEST_FAKE_CLOCK_H
