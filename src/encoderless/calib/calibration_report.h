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
// The report as text in flash with a few escapes, walked by one small interpreter (each print call
// written out is ~25 bytes of AVR code; the escapes are 2-3 bytes of text):
//   kFmtFloat, offset + 1, digits   the float at that byte offset of the record, with that many decimals
//   kFmtPulse, offset + 1           the uint16_t at that offset
// (offset + 1, so that offset 0 is not the text's end)
//   '\n'                        end of line
constexpr char kFmtFloat = '\x01';
constexpr char kFmtPulse = '\x02';

template <class Out>
void printFormat(Out& out, const void* base, const char* fmt) {
  const uint8_t* b = static_cast<const uint8_t*>(base);
  for (char c; (c = flashByte(fmt++)) != 0;) {
    if (c == '\n') {
      out.println();
    } else if (c == kFmtFloat || c == kFmtPulse) {
      const uint8_t offset = uint8_t(uint8_t(flashByte(fmt++)) - 1);
      if (c == kFmtFloat) {
        float v;
        memcpy(&v, b + offset, sizeof v);
        out.print(v, uint8_t(flashByte(fmt++)));
      } else {
        uint16_t v;
        memcpy(&v, b + offset, sizeof v);
        out.print(unsigned(v));
      }
    } else {
      out.print(c);
    }
  }
}
}  // namespace detail

/// Prints the record over several lines. Blocks on the output only.
template <class Out>
void printCalibration(Out& out, const CalibrationRecord& r) {
  using detail::printFormat;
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
  // Offsets (+ 1) as bytes in the texts: every field sits below 208, the record's size.
  static_assert(offsetof(CalibrationRecord, gyroScale) == 4 && offsetof(CalibrationRecord, pidKp) == 72 &&
                    offsetof(CalibrationRecord, pidKi) == 76 && offsetof(CalibrationRecord, pidKd) == 80 &&
                    offsetof(CalibrationRecord, pidKu) == 84 && offsetof(CalibrationRecord, pidTuS) == 88 &&
                    offsetof(CalibrationRecord, irKVoltCm) == 188 && offsetof(CalibrationRecord, irCVolt) == 192 &&
                    offsetof(ServoSideCalib, topRateRadS) == 4 && offsetof(ServoSideCalib, deadZonePulseUs) == 10 &&
                    offsetof(ServoSideCalib, topPulseUs) == 12,
                "the report's texts give these offsets as numbers");
  printFormat(out, &r, reinterpret_cast<const char*>(ENCODERLESS_FSTR("gyro: bias \x01\x01\x03 deg/s, scale \x01\x05\x04\n")));
  for (uint8_t k = 0; k < 4; ++k) {  // left forward, left backward, right forward, right backward
    out.print(k < 2 ? ENCODERLESS_FSTR("left  motor ") : ENCODERLESS_FSTR("right motor "));
    out.print((k & 1) ? ENCODERLESS_FSTR("backward: ") : ENCODERLESS_FSTR("forward:  "));
    printFormat(out, &r.servo[k >> 1][k & 1],
                reinterpret_cast<const char*>(ENCODERLESS_FSTR(
                    "dead zone edge \x02\x0B us (\x01\x01\x03 rad/s), top \x02\x0D us (\x01\x05\x03 rad/s)\n")));
  }
  out.print(ENCODERLESS_FSTR("yaw PID: "));
  out.print(toString(TuningRule(r.pidRule)));
  printFormat(out, &r, reinterpret_cast<const char*>(ENCODERLESS_FSTR(
                           " from Ku \x01\x55\x02 1/s, Tu \x01\x59\x03 s: Kp \x01\x49\x03 1/s, Ki \x01\x4D\x03"
                           " 1/s^2, Kd \x01\x51\x04\n")));
  for (uint8_t d = 0; d < 2; ++d) {
    out.print(d ? ENCODERLESS_FSTR("speed backward:") : ENCODERLESS_FSTR("speed forward:"));
    for (uint8_t i = 0; i < r.speedPointCount[d] && i < kSpeedPointsMax; ++i) {
      out.print(i ? ENCODERLESS_FSTR(", ") : ENCODERLESS_FSTR(" "));
      printFormat(out, &r.speed[d][i], reinterpret_cast<const char*>(ENCODERLESS_FSTR("\x01\x01\x02 rad/s -> \x01\x05\x02 cm/s")));
    }
    out.println();
  }
  printFormat(out, &r, reinterpret_cast<const char*>(ENCODERLESS_FSTR("IR: K \x01\xBD\x02 V*cm, C \x01\xC1\x03 V\n")));
}

}  // namespace encoderless

#endif  // ENCODERLESS_CALIB_CALIBRATION_REPORT_H
