// A readable report of a calibration record, every parameter with its unit, for Serial. `Out` is
// anything with Arduino Print's print(FlashStr), print(float, digits), print(unsigned), print(char), println().
#ifndef ENCODERLESS_CALIB_CALIBRATION_REPORT_H
#define ENCODERLESS_CALIB_CALIBRATION_REPORT_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>
#if defined(__AVR__)
#include <avr/pgmspace.h>
#endif

#include "../control/tuning_rules.h"
#include "../core/flash_string.h"
#include "calibration_record.h"

namespace encoderless {

namespace detail {
/// One printed number of the report: the text before it (entry `text` of the packed texts below), the float
/// field at byte `offset` of the record (kReportNoValue: text only), and its decimals; kReportEol
/// in `digits` ends the line after it. A table walked by one loop: each print call written out is
/// ~25 bytes of AVR code.
struct ReportItem {
  uint8_t text, offset, digits;
};
constexpr uint8_t kReportNoValue = 0xFF;
constexpr uint8_t kReportEol = 0x80;

template <class Out>
void printReportItems(Out& out, const CalibrationRecord& r, uint8_t from, uint8_t to) {
  static const ReportItem kItems[]
#if defined(__AVR__)
      PROGMEM
#endif
      = {
          {0, offsetof(CalibrationRecord, gyroBiasDps), 3},           // 0: gyro line
          {1, offsetof(CalibrationRecord, gyroScale), 4 | kReportEol},
          {2, offsetof(CalibrationRecord, pidKu), 2},                 // 2: PID line, after the rule
          {3, offsetof(CalibrationRecord, pidTuS), 3},
          {4, offsetof(CalibrationRecord, pidKp), 3},
          {5, offsetof(CalibrationRecord, pidKi), 3},
          {6, offsetof(CalibrationRecord, pidKd), 4 | kReportEol},
          {7, offsetof(CalibrationRecord, irKVoltCm), 2},             // 7: IR line
          {8, offsetof(CalibrationRecord, irCVolt), 3},
          {9, kReportNoValue, kReportEol},
      };
  for (; from < to; ++from) {
    ReportItem it;
#if defined(__AVR__)
    memcpy_P(&it, &kItems[from], sizeof it);
#else
    it = kItems[from];
#endif
    out.print(packedFlashString(ENCODERLESS_FSTR("gyro: bias \0 deg/s, scale \0 from Ku \0 1/s, Tu \0 s: Kp \0"
                                                 " 1/s, Ki \0 1/s^2, Kd \0IR: K \0 V*cm, C \0 V"),
                                it.text));
    if (it.offset != kReportNoValue) {
      float v;
      memcpy(&v, reinterpret_cast<const uint8_t*>(&r) + it.offset, sizeof v);
      out.print(v, it.digits & 0x0F);
    }
    if (it.digits & kReportEol) out.println();
  }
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
    for (uint8_t i = 0; i < 5; ++i)
      if (r.stepsDone & (1u << i)) {
        out.print(' ');
        out.print(char('A' + i));
      }
    if (r.stepsDone & kStepThesisMode) out.print(ENCODERLESS_FSTR(" (thesis mode)"));
  }
  out.println();
  detail::printReportItems(out, r, 0, 2);
  for (uint8_t k = 0; k < 4; ++k) {  // left forward, left backward, right forward, right backward
    const ServoSideCalib& s = r.servo[k >> 1][k & 1];
    out.print(k < 2 ? ENCODERLESS_FSTR("left  motor ") : ENCODERLESS_FSTR("right motor "));
    out.print((k & 1) ? ENCODERLESS_FSTR("backward: ") : ENCODERLESS_FSTR("forward:  "));
    for (uint8_t e = 0; e < 2; ++e) {  // the dead-zone edge, then the top
      out.print(e ? ENCODERLESS_FSTR(", top ") : ENCODERLESS_FSTR("dead zone edge "));
      out.print(unsigned(e ? s.topPulseUs : s.deadZonePulseUs));
      out.print(ENCODERLESS_FSTR(" us ("));
      out.print(e ? s.topRateRadS : s.deadZoneRateRadS, 3);
      out.print(ENCODERLESS_FSTR(" rad/s)"));
    }
    out.println();
  }
  out.print(ENCODERLESS_FSTR("yaw PID: "));
  out.print(toString(TuningRule(r.pidRule)));
  detail::printReportItems(out, r, 2, 7);
  for (uint8_t d = 0; d < 2; ++d) {
    out.print(d ? ENCODERLESS_FSTR("speed backward:") : ENCODERLESS_FSTR("speed forward:"));
    for (uint8_t i = 0; i < r.speedPointCount[d] && i < kSpeedPointsMax; ++i) {
      out.print(i ? ENCODERLESS_FSTR(", ") : ENCODERLESS_FSTR(" "));
      out.print(r.speed[d][i].commandRadS, 2);
      out.print(ENCODERLESS_FSTR(" rad/s -> "));
      out.print(r.speed[d][i].speedCmS, 2);
      out.print(ENCODERLESS_FSTR(" cm/s"));
    }
    out.println();
  }
  detail::printReportItems(out, r, 7, 10);
}

}  // namespace encoderless

#endif  // ENCODERLESS_CALIB_CALIBRATION_REPORT_H
