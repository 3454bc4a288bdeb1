// ServoOutput seam fake: records every command with the time it was given (from a FakeClock).
#ifndef ENCODERLESS_TEST_FAKE_SERVO_H
#define ENCODERLESS_TEST_FAKE_SERVO_H

#include <stddef.h>
#include <stdint.h>

#include <vector>

#include "fakes/fake_clock.h"

namespace encoderless {
namespace fakes {

class FakeServo {
 public:
  /// One command: a pulse width (µs) from timeUs on, or stopped (no pulses).
  struct Event {
    uint32_t timeUs;
    uint16_t pulseUs;  ///< 0 when stopped
    bool stopped;
  };

  explicit FakeServo(const FakeClock& clock) : clock_(clock) {}

  // The ServoOutput seam.
  void writeMicroseconds(uint16_t pulseUs) {
    active_ = true;
    pulseUs_ = pulseUs;
    history_.push_back(Event{clock_.now(), pulseUs, false});
  }
  void stop() {
    active_ = false;
    history_.push_back(Event{clock_.now(), 0, true});
  }
  bool active() const { return active_; }

  /// The pulse being sent now (µs), 0 when stopped or never written.
  uint16_t pulseUs() const { return active_ ? pulseUs_ : 0; }
  const std::vector<Event>& history() const { return history_; }
  size_t writes() const {
    size_t n = 0;
    for (const Event& e : history_) n += e.stopped ? 0 : 1;
    return n;
  }
  /// The command in force at timeUs (stopped before the first command).
  Event at(uint32_t timeUs) const {
    Event cur{0, 0, true};
    for (const Event& e : history_) {
      if (e.timeUs > timeUs) break;
      cur = e;
    }
    return cur;
  }
  void clearHistory() { history_.clear(); }

 private:
  const FakeClock& clock_;
  std::vector<Event> history_;
  uint16_t pulseUs_ = 0;
  bool active_ = false;
};

}  // namespace fakes
}  // namespace encoderless

#endif  // ENCODERLESS_TEST_FAKE_SERVO_H
