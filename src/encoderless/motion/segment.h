// One queued motion of the planner. Headings are absolute (continuous degrees, CCW positive), so
// the error of one turn does not carry into the next segment.
#ifndef ENCODERLESS_MOTION_SEGMENT_H
#define ENCODERLESS_MOTION_SEGMENT_H

#include <stdint.h>

#include "../core/flash_string.h"

namespace encoderless {

enum class SegmentKind : uint8_t {
  None = 0,   ///< nothing running
  Straight,   ///< distance at a speed, heading held
  Turn,       ///< in place to a heading
  Arc,        ///< distance while the heading target moves linearly with the distance
  Drive,      ///< speed and turn rate until stop() (or a duration)
  Pause       ///< stand still for a time
};

inline FlashStr toString(SegmentKind k) {
  switch (k) {
    case SegmentKind::None: return ENCODERLESS_FSTR("none");
    case SegmentKind::Straight: return ENCODERLESS_FSTR("straight");
    case SegmentKind::Turn: return ENCODERLESS_FSTR("turn");
    case SegmentKind::Arc: return ENCODERLESS_FSTR("arc");
    case SegmentKind::Drive: return ENCODERLESS_FSTR("drive");
    case SegmentKind::Pause: return ENCODERLESS_FSTR("pause");
  }
  return ENCODERLESS_FSTR("?");
}

/// 13 bytes: no kind needs more than three numbers, so pairs that never meet share storage.
struct Segment {
  SegmentKind kind;
  union {
    float distanceCm;  ///< Straight/Arc: signed (negative = backward), cm
    float durationS;   ///< Pause: time; Drive: time, 0 = until stop(); s
  };
  float speedCmS;  ///< Straight/Arc: magnitude (> 0); Drive: signed; cm/s
  union {
    float headingDeltaDeg;  ///< Turn/Arc: change of the heading target, deg (CCW positive)
    float yawRateDps;       ///< Drive: turn rate of the heading target, deg/s
  };
};

}  // namespace encoderless

#endif  // ENCODERLESS_MOTION_SEGMENT_H
