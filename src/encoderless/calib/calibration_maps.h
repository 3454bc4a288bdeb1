// From a calibration record to what drives the robot: each motor's servo map (the thesis's line
// from the dead-zone edge to the top of the linear region, per direction) and the speed model.
#ifndef ENCODERLESS_CALIB_CALIBRATION_MAPS_H
#define ENCODERLESS_CALIB_CALIBRATION_MAPS_H

#include <stdint.h>

#include "../motion/speed_model.h"
#include "../motor/servo_map.h"
#include "calibration_record.h"

namespace encoderless {

/// The servo map of one motor from its two calibrated sides. Invalid map if they are unusable.
inline ServoMap servoMapFromCalibration(const ServoSideCalib& a, const ServoSideCalib& b) {
  ServoDirection d[2];
  for (uint8_t i = 0; i < 2; ++i) {  // a loop, not two calls: one copy of the line's code on AVR
    const ServoSideCalib& s = i == 0 ? a : b;
    d[i] = ServoMap::lineThrough(s.deadZonePulseUs, s.deadZoneRateRadS, s.topPulseUs, s.topRateRadS);
  }
  ServoMap m;
  if (d[0].topRateRadS > 0.0f) m.set(d[0], d[1]);
  else m.set(d[1], d[0]);
  return m;
}

static_assert(SpeedModel::kMaxPoints >= kSpeedPointsMax, "the planner's speed model must hold every calibrated point");

/// Fills m with the calibrated points (forward and backward), in place: a SpeedModel is ~200 B,
/// and a copy of it on an Uno's stack, next to a sketch's calibration record, was what overflowed.
inline void loadSpeedModel(SpeedModel& m, const CalibrationRecord& r) {
  m.clear();
  for (uint8_t d = 0; d < 2; ++d)
    for (uint8_t i = 0; i < r.speedPointCount[d] && i < kSpeedPointsMax; ++i)
      m.addPoint(d == kBackward, r.speed[d][i].commandRadS, r.speed[d][i].speedCmS);
}

/// The planner's speed model from the calibrated points (a copy; see loadSpeedModel()).
inline SpeedModel speedModelFromCalibration(const CalibrationRecord& r) {
  SpeedModel m;
  loadSpeedModel(m, r);
  return m;
}

}  // namespace encoderless

#endif  // ENCODERLESS_CALIB_CALIBRATION_MAPS_H
