// Blocking convenience for simple sketches: run the planner until its queue is done, keeping the
// gyro updated. Bounded: every segment has a timeout, so this always returns.
#ifndef ENCODERLESS_MOTION_BLOCKING_H
#define ENCODERLESS_MOTION_BLOCKING_H

#include "../core/status.h"

namespace encoderless {

/// Loops { imu.update(now); planner.update(now, imu.yawDeg()); } on `clock.micros()` until the
/// planner is idle. Returns Ok, or the first failure (Timeout, Stalled). Blocks for the motion.
/// Imu: any type with update(uint32_t) and float yawDeg() const; Clock: uint32_t micros().
template <class Planner, class Imu, class Clock>
Status runMotion(Planner& planner, Imu& imu, Clock& clock) {
  for (;;) {
    const uint32_t now = clock.micros();
    imu.update(now);
    const Status s = planner.update(now, imu.yawDeg());
    if (s != Status::Busy) return s;
  }
}

}  // namespace encoderless

#endif  // ENCODERLESS_MOTION_BLOCKING_H
