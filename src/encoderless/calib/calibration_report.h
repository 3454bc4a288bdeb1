// A readable report of a calibration record, every parameter with its unit, for Serial. `Out` is
// anything with Arduino Print's print(FlashStr), print(float, digits), print(unsigned), println().
#ifndef ENCODERLESS_CALIB_CALIBRATION_REPORT_H
#define ENCODERLESS_CALIB_CALIBRATION_REPORT_H

#include <stdint.h>

#include "../control/tuning_rules.h"
#include "../core/flash_string.h"
#include "calibration_record.h"

namespace encoderless {

namespace detail {
template <class Out>
void printSide(Out& out, const ServoSideCalib& s) {
  out.print(ENCODERLESS_FSTR("dead zone edge "));
  out.print(unsigned(s.deadZonePulseUs));
  out.print(ENCODERLESS_FSTR(" us ("));
  out.print(s.deadZoneRateRadS, 3);
  out.print(ENCODERLESS_FSTR(" rad/s), top "));
  out.print(unsigned(s.topPulseUs));
  out.print(ENCODERLESS_FSTR(" us ("));
  out.print(s.topRateRadS, 3);
  out.print(ENCODERLESS_FSTR(" rad/s)"));
}

template <class Out>
void printSpeeds(Out& out, const CalibrationRecord& r, uint8_t dir) {
  for (uint8_t i = 0; i < r.speedPointCount[dir] && i < kSpeedPointsMax; ++i) {
    out.print(i ? ENCODERLESS_FSTR(", ") : ENCODERLESS_FSTR(" "));
    out.print(r.speed[dir][i].commandRadS, 2);
    out.print(ENCODERLESS_FSTR(" rad/s -> "));
    out.print(r.speed[dir][i].speedCmS, 2);
    out.print(ENCODERLESS_FSTR(" cm/s"));
  }
  out.println();
}
}  // namespace detail

/// Prints the record over several lines. Blocks on the output only.
template <class Out>
void printCalibration(Out& out, const CalibrationRecord& r) {
  out.print(ENCODERLESS_FSTR("calibration: "));
  if (r.stepsDone == 0) {
    out.print(ENCODERLESS_FSTR("defaults (nothing measured on this robot)"));
  } else {
    out.print(r.calibrationDurationS, 1);
    out.print(ENCODERLESS_FSTR(" s, steps"));
    const char names[] = {'A', 'B', 'C', 'D', 'E'};
    for (uint8_t i = 0; i < 5; ++i)
      if (r.stepsDone & (1u << i)) {
        out.print(ENCODERLESS_FSTR(" "));
        out.print(names[i]);
      }
    if (r.stepsDone & kStepThesisMode) out.print(ENCODERLESS_FSTR(" (thesis mode)"));
  }
  out.println();
  out.print(ENCODERLESS_FSTR("gyro: bias "));
  out.print(r.gyroBiasDps, 3);
  out.print(ENCODERLESS_FSTR(" deg/s, scale "));
  out.print(r.gyroScale, 4);
  out.println();
  for (uint8_t m = 0; m < 2; ++m)
    for (uint8_t d = 0; d < 2; ++d) {
      out.print(m == kLeftMotor ? ENCODERLESS_FSTR("left  motor ") : ENCODERLESS_FSTR("right motor "));
      out.print(d == kForward ? ENCODERLESS_FSTR("forward:  ") : ENCODERLESS_FSTR("backward: "));
      detail::printSide(out, r.servo[m][d]);
      out.println();
    }
  out.print(ENCODERLESS_FSTR("yaw PID: "));
  out.print(toString(TuningRule(r.pidRule)));
  out.print(ENCODERLESS_FSTR(" from Ku "));
  out.print(r.pidKu, 2);
  out.print(ENCODERLESS_FSTR(" 1/s, Tu "));
  out.print(r.pidTuS, 3);
  out.print(ENCODERLESS_FSTR(" s: Kp "));
  out.print(r.pidKp, 3);
  out.print(ENCODERLESS_FSTR(" 1/s, Ki "));
  out.print(r.pidKi, 3);
  out.print(ENCODERLESS_FSTR(" 1/s^2, Kd "));
  out.print(r.pidKd, 4);
  out.println();
  out.print(ENCODERLESS_FSTR("speed forward:"));
  detail::printSpeeds(out, r, kForward);
  out.print(ENCODERLESS_FSTR("speed backward:"));
  detail::printSpeeds(out, r, kBackward);
  out.print(ENCODERLESS_FSTR("IR: K "));
  out.print(r.irKVoltCm, 2);
  out.print(ENCODERLESS_FSTR(" V*cm, C "));
  out.print(r.irCVolt, 3);
  out.print(ENCODERLESS_FSTR(" V"));
  out.println();
}

}  // namespace encoderless

#endif  // ENCODERLESS_CALIB_CALIBRATION_REPORT_H
