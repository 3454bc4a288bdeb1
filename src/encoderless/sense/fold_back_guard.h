// Plausibility check against the Sharp fold-back. Below ~6 cm the sensor's output falls again, so
// a wall at 1-3 cm reads like 12-20 cm, and a single reading cannot show it (sharp_ir_model.h).
// The history can, together with which way the robot is driving:
//  - driving toward the wall, the reading passes the peak (TooClose) before it can fold back, and
//    a reading that grows by more than jumpCm near the wall is not possible with a fixed wall;
//  - after that, readings are suspect until the robot has driven away from the wall through the
//    peak again (a TooClose while moving away, then an in-range reading).
// While latched, every in-range reading is reported TooClose. Still or unknown motion keeps the
// latch (nothing tells fold-back from a real distance then), so call reset() when the robot was
// moved by hand. What it cannot catch: a robot switched on, or placed, already inside the
// fold-back; there is no history then.
#ifndef ENCODERLESS_SENSE_FOLD_BACK_GUARD_H
#define ENCODERLESS_SENSE_FOLD_BACK_GUARD_H

#include <stdint.h>

#include "../core/status.h"
#include "sharp_ir_model.h"

namespace encoderless {

/// Which way the robot is going relative to the wall the sensor faces.
enum class WallMotion : int8_t { Away = -1, StillOrUnknown = 0, Toward = 1 };

class FoldBackGuard {
 public:
  /// nearCm: readings below it count as "at the wall" for the jump rule (default: the rated
  /// 10 cm plus 4 cm). jumpCm: a growth larger than this, while driving toward the wall from
  /// there, is taken as fold-back (default 3 cm, several times the noise at 10-14 cm).
  explicit FoldBackGuard(float nearCm = kSharpMinCm + 4.0f, float jumpCm = 3.0f)
      : nearCm_(nearCm), jumpCm_(jumpCm) {}

  /// Forget the history (e.g. after the robot was picked up).
  void reset() {
    latched_ = false;
    leftPeak_ = false;
    hasLast_ = false;
  }

  /// Feed each new filtered reading (status and distance from SharpIr or toDistanceCm) with the
  /// current motion; returns the status to use: TooClose instead of Ok while the reading is
  /// suspect, otherwise the reading's own status. Blocks on nothing.
  Status update(Status reading, float distanceCm, WallMotion motion) {
    if (reading == Status::TooClose) {
      latched_ = true;
      // At the peak: moving away from here reaches the rated range next; toward, the fold-back.
      if (motion == WallMotion::Away) leftPeak_ = true;
      if (motion == WallMotion::Toward) leftPeak_ = false;
      hasLast_ = false;
      return Status::TooClose;
    }
    if (reading != Status::Ok) return reading;  // absent / out of range / no data: say so
    if (latched_) {
      if (motion == WallMotion::Away && leftPeak_) {
        latched_ = false;
        leftPeak_ = false;
      } else {
        if (motion == WallMotion::Toward) leftPeak_ = false;
        return Status::TooClose;
      }
    } else if (motion == WallMotion::Toward && hasLast_ && last_ < nearCm_ &&
               distanceCm > last_ + jumpCm_) {
      latched_ = true;  // jumped past the peak between two readings
      hasLast_ = false;
      return Status::TooClose;
    }
    last_ = distanceCm;
    hasLast_ = true;
    return Status::Ok;
  }

  /// True while readings are taken as fold-back.
  bool latched() const { return latched_; }

 private:
  float nearCm_, jumpCm_;
  float last_ = 0.0f;
  bool latched_ = false;
  bool leftPeak_ = false;
  bool hasLast_ = false;
};

}  // namespace encoderless

#endif  // ENCODERLESS_SENSE_FOLD_BACK_GUARD_H
