// Everything self-calibration learns about one robot, as one plain struct that is held in RAM once
// and stored byte for byte by CalibrationStore. The field order (floats, then 16-bit, then 8-bit
// fields, padded by hand to a multiple of 4) gives the same 208-byte layout on AVR and on the host,
// so an EEPROM image written by the simulator reads the same on the robot. Changing the layout
// means bumping kCalibrationFormatVersion (the store then reports the old record as OldVersion).
#ifndef ENCODERLESS_CALIB_CALIBRATION_RECORD_H
#define ENCODERLESS_CALIB_CALIBRATION_RECORD_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>
#if defined(__AVR__)
#include <avr/pgmspace.h>
#endif

#include "../core/flash_string.h"
#include "../core/numeric.h"
#include "../control/tuning_rules.h"

namespace encoderless {

/// Format of CalibrationRecord; the store refuses other versions. Bump on any layout change.
constexpr uint8_t kCalibrationFormatVersion = 2;
/// Library version written into each record, major*10000 + minor*100 + patch (0.1.0), the
/// encoding of ENCODERLESS_VERSION in Encoderless.h (checked below when included through it).
constexpr uint16_t kCalibrationLibraryVersion = 100;
#if defined(ENCODERLESS_VERSION)
static_assert(kCalibrationLibraryVersion == ENCODERLESS_VERSION, "update kCalibrationLibraryVersion");
#endif

/// Motor index into CalibrationRecord::servo.
constexpr uint8_t kLeftMotor = 0;
constexpr uint8_t kRightMotor = 1;
/// Wheel direction index: the pulse side that rolls this wheel forward (robot moves forward) or back.
constexpr uint8_t kForward = 0;
constexpr uint8_t kBackward = 1;
/// Linear speed points kept per direction.
constexpr uint8_t kSpeedPointsMax = 6;

/// Bits of CalibrationRecord::stepsDone: which calibration steps produced the stored values.
constexpr uint8_t kStepGyro = 0x01;         ///< A: gyro bias at rest
constexpr uint8_t kStepDeadZone = 0x02;     ///< B: dead-zone edges
constexpr uint8_t kStepTop = 0x04;          ///< C: top of the linear region
constexpr uint8_t kStepPidTune = 0x08;      ///< D: yaw PID auto-tune
constexpr uint8_t kStepLinearSpeed = 0x10;  ///< E: linear speed model from the IR ranger
constexpr uint8_t kStepIrFit = 0x20;        ///< IR K, C measured (not the thesis defaults)
constexpr uint8_t kStepRelayTuner = 0x40;   ///< D used the relay tuner (else the thesis's Kp/1.5 search)
constexpr uint8_t kStepThesisMode = 0x80;   ///< calibrated in thesis-faithful mode
constexpr uint8_t kStepsAll = 0x1F;         ///< A..E all ran

/// One motor driven to one wheel direction: the servo map's line from the dead-zone edge to the
/// top of the linear region. Rates are robot yaw rates (CCW positive) while only this wheel turns.
struct ServoSideCalib {
  float deadZoneRateRadS;    ///< yaw rate at deadZonePulseUs, rad/s, signed (≈ ±0.05–0.15)
  float topRateRadS;         ///< yaw rate at topPulseUs, rad/s, signed (≈ ±1.15)
  uint16_t stopPulseUs;      ///< pulse that stops this wheel (inside the dead band), µs
  uint16_t deadZonePulseUs;  ///< first pulse past the dead band that turns the wheel, µs
  uint16_t topPulseUs;       ///< last pulse of the linear region (saturation beyond), µs
  int8_t yawSign;            ///< learned sign of the yaw rate this side gives: +1, -1 (0 = unknown)
  uint8_t reserved;          ///< 0; keeps the layout identical on AVR and host
};

/// One point of the linear speed model: wheel command (rad/s of yaw per wheel, as in the thesis)
/// against real speed. Both are magnitudes; the direction is the array index.
struct SpeedPoint {
  float commandRadS;  ///< per-wheel rate command magnitude, rad/s (> 0)
  float speedCmS;     ///< measured robot speed magnitude, cm/s (> 0)
};

struct CalibrationRecord {
  float gyroBiasDps;              ///< z-rate bias at rest, subtracted from readings, °/s
  float gyroScale;                ///< z-rate scale-factor correction, multiplies readings (1.0 = none)
  ServoSideCalib servo[2][2];     ///< [kLeftMotor|kRightMotor][kForward|kBackward]
  float pidKp;                    ///< yaw PID proportional gain, (rate)/(angle) = 1/s
  float pidKi;                    ///< integral gain, (rate)/(angle·s) = 1/s²
  float pidKd;                    ///< derivative gain, (rate)/(angle/s), dimensionless
  float pidKu;                    ///< ultimate gain found by the tuner, 1/s
  float pidTuS;                   ///< ultimate period found by the tuner, s
  SpeedPoint speed[2][kSpeedPointsMax];  ///< [kForward|kBackward][i], command ascending
  float irKVoltCm;                ///< Sharp model v = K/d + C: K, V·cm
  float irCVolt;                  ///< Sharp model: C, V
  float calibrationDurationS;     ///< how long the self-calibration took, s
  uint16_t libraryVersion;        ///< kCalibrationLibraryVersion of the writer
  uint8_t speedPointCount[2];     ///< points used in speed[dir], 0..kSpeedPointsMax
  uint8_t pidRule;                ///< uint8_t(TuningRule) that gave pidKp/Ki/Kd from Ku, Tu
  uint8_t stepsDone;              ///< kStep* bits
  uint8_t reserved[2];            ///< 0; pads to a multiple of 4 (same size on AVR and host)

  /// The thesis's typical values (GNBot, SM-S4303R servos, lab table): a robot can move with them
  /// before it has been calibrated. stepsDone = 0 says none of it was measured on this robot.
  static CalibrationRecord defaults();
  /// The same written into this record: no second ~200 B record on the stack (an Uno's setup()
  /// has little more than 600 B of stack left beside a Robot).
  void setDefaults();

  /// Ranges sanity check of every field (finite floats, pulses 500–2500 µs, consistent servo sides,
  /// positive gains, ascending speed points). False if anything is out of range; see problem().
  bool isPlausible() const { return problemIndex() == kNoProblem; }

  /// Name of the first implausible field, or nullptr when the record is plausible.
  FlashStr problem() const;

 private:
  // problem() as an index into its list of names (kNoProblem: plausible), so that isPlausible()
  // does not carry the names into a sketch.
  static constexpr uint8_t kNoProblem = 0xFF;
  uint8_t problemIndex() const;

 public:
};

/// Bytes of the record; fixed so the stored layout does not depend on the compiler.
constexpr size_t kCalibrationRecordSize = 208;
static_assert(sizeof(ServoSideCalib) == 16, "ServoSideCalib layout must not depend on the target");
static_assert(sizeof(CalibrationRecord) == kCalibrationRecordSize,
              "CalibrationRecord layout must not depend on the target");

namespace detail {

/// v in [lo, hi] (finite bounds): false for NaN, which fails every comparison, and for +-inf.
inline bool finiteIn(float v, float lo, float hi) { return v >= lo && v <= hi; }

inline bool pulseOk(uint16_t p) { return p >= 500 && p <= 2500; }

/// -1, 0, +1 for the side of pulse p relative to stop.
inline int8_t pulseSide(uint16_t p, uint16_t stop) { return p > stop ? 1 : (p < stop ? -1 : 0); }

/// The bits of v (IEEE single precision).
inline uint32_t floatBits(float v) {
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  return bits;
}

/// a < b for a, b >= +0 and not NaN (e.g. distances): positive IEEE floats order like their
/// bits, so this is an integer comparison (on AVR a float one is a library call plus moves).
inline bool lessPositive(float a, float b) { return floatBits(a) < floatBits(b); }

inline bool sideOk(const ServoSideCalib& s) {
  if (!pulseOk(s.stopPulseUs) || !pulseOk(s.deadZonePulseUs) || !pulseOk(s.topPulseUs)) return false;
  if (uint8_t(s.yawSign + 1) > 2 || s.reserved != 0) return false;
  // The top lies beyond the dead-zone edge, on the same side of the stop pulse (or the edge on it).
  const int16_t top = int16_t(s.topPulseUs - s.stopPulseUs), dead = int16_t(s.deadZonePulseUs - s.stopPulseUs);
  if (top > 0 ? !(dead >= 0 && dead < top) : !(top < 0 && dead <= 0 && dead > top)) return false;
  // The rates in integers (on AVR every float comparison is a library call): for IEEE floats the
  // magnitude bits order like the magnitudes, and NaN and inf lie above every finite value.
  const uint32_t dz = floatBits(s.deadZoneRateRadS), tp = floatBits(s.topRateRadS);
  const uint32_t dzMag = dz & 0x7FFFFFFFUL, tpMag = tp & 0x7FFFFFFFUL;
  const uint32_t kMax = 0x41A00000UL;  // 20 rad/s
  if (tpMag > kMax || dzMag > kMax) return false;
  // Rate grows from the edge to the top and keeps its sign.
  if (tpMag <= dzMag) return false;
  if (dzMag != 0 && ((dz ^ tp) >> 31) != 0) return false;
  return s.yawSign == 0 || (s.yawSign < 0) == ((tp >> 31) != 0);
}

/// A range check of one float field of the record (kept in flash on AVR): its byte offset, bounds.
/// A range check of one float field of the record (kept in flash on AVR): its byte offset, the
/// index of its name in problem()'s list, bounds.
struct FieldRange {
  uint8_t offset, name;
  float lo, hi;
};

}  // namespace detail

inline CalibrationRecord CalibrationRecord::defaults() {
  CalibrationRecord r;
  r.setDefaults();
  return r;
}

inline void CalibrationRecord::setDefaults() {
  // One constant in flash on AVR, copied out (field by field assignments cost ~700 B of code there;
  // a plain const table would be copied into RAM for the whole run).
  static const CalibrationRecord kDefaults
#if defined(__AVR__)
      PROGMEM
#endif
      = {
          0.0f,  // gyroBiasDps
          1.0f,  // gyroScale
          // Thesis sweep (motor_sweep_same_wheels): dead band 1435–1507 µs, centre ≈ 1471 µs,
          // ±1.15 rad/s at 1300 / 1650 µs, the same for both servos; short pulses turn the robot
          // clockwise with either wheel (thesis yaw is clockwise-positive, here CCW), so short
          // pulses roll the left wheel forward and the right wheel backward.
          // {deadZoneRateRadS, topRateRadS, stopPulseUs, deadZonePulseUs, topPulseUs, yawSign, reserved}
          {{{-0.05f, -1.15f, 1471, 1435, 1300, -1, 0}, {0.05f, 1.15f, 1471, 1507, 1650, 1, 0}},    // left fwd, back
           {{0.05f, 1.15f, 1471, 1507, 1650, 1, 0}, {-0.05f, -1.15f, 1471, 1435, 1300, -1, 0}}},  // right fwd, back
          // Thesis auto-tune log (pid_autotune_trace_1): Ku = 12.3, Tu = 0.31 s, Tyreus–Luyben:
          // Kp = Ku/2.2, Ki = Kp/(2.2 Tu), Kd = Kp·Tu/6.3.
          12.3f / 2.2f,                   // pidKp
          12.3f / 2.2f / (2.2f * 0.31f),  // pidKi
          12.3f / 2.2f * 0.31f / 6.3f,    // pidKd
          12.3f,                          // pidKu
          0.31f,                          // pidTuS
          // Thesis lab-table speed log (linear_speed_1), forward and backward: {command, speed}.
          {{{0.1f, 0.87f}, {0.4f, 3.66f}, {0.7f, 6.17f}, {1.0f, 9.28f}, {0.0f, 0.0f}, {0.0f, 0.0f}},
           {{0.1f, 1.26f}, {0.4f, 4.11f}, {0.7f, 6.52f}, {1.0f, 9.06f}, {0.0f, 0.0f}, {0.0f, 0.0f}}},
          21.6f,  // irKVoltCm
          0.16f,  // irCVolt
          0.0f,   // calibrationDurationS
          kCalibrationLibraryVersion,
          {4, 4},  // speedPointCount
          uint8_t(TuningRule::TyreusLuybenPid),
          0,       // stepsDone: none of it was measured on this robot
          {0, 0},  // reserved
      };
  copyFromFlash(*this, kDefaults);
}

inline FlashStr CalibrationRecord::problem() const {
  const uint8_t bad = problemIndex();
  return bad == kNoProblem ? nullptr : packedFlashString(ENCODERLESS_FSTR(
      "gyroBiasDps\0gyroScale\0servo side\0servo directions on one pulse side\0servo direction signs\0"  // 0-4
      "pidKp\0pidKi\0pidKd\0pidKu\0pidTuS\0pidRule\0"                                                 // 5-10
      "speedPointCount\0speed point\0speed points not ascending\0"                                    // 11-13
      "irKVoltCm\0irCVolt\0calibrationDurationS"),                                                    // 14-16
      bad);
}

inline uint8_t CalibrationRecord::problemIndex() const {
  // The float fields with plain ranges (a table: on AVR every comparison written out costs ~30
  // bytes of code). A record with several problems names the first found: these, then the servo
  // sides, the rule and the speed points.
  static const detail::FieldRange kRanges[]
#if defined(__AVR__)
      PROGMEM
#endif
      = {
          {offsetof(CalibrationRecord, gyroBiasDps), 0, -50.0f, 50.0f},
          {offsetof(CalibrationRecord, gyroScale), 1, 0.5f, 1.5f},
          {offsetof(CalibrationRecord, pidKp), 5, 1e-4f, 1000.0f},
          {offsetof(CalibrationRecord, pidKi), 6, 0.0f, 10000.0f},
          {offsetof(CalibrationRecord, pidKd), 7, 0.0f, 1000.0f},
          {offsetof(CalibrationRecord, pidKu), 8, 0.0f, 10000.0f},
          {offsetof(CalibrationRecord, pidTuS), 9, 0.0f, 10.0f},
          {offsetof(CalibrationRecord, irKVoltCm), 14, 1.0f, 200.0f},
          {offsetof(CalibrationRecord, irCVolt), 15, -1.0f, 5.0f},
          {offsetof(CalibrationRecord, calibrationDurationS), 16, 0.0f, 3600.0f},
      };
  static_assert(kCalibrationRecordSize <= 255, "FieldRange offsets are one byte");
  for (uint8_t k = 0; k < sizeof kRanges / sizeof kRanges[0]; ++k) {
    detail::FieldRange c;
    copyFromFlash(c, kRanges[k]);
    float v;
    memcpy(&v, reinterpret_cast<const uint8_t*>(this) + c.offset, sizeof v);
    if (!detail::finiteIn(v, c.lo, c.hi)) return c.name;
  }
  for (uint8_t m = 0; m < 2; ++m) {
    const ServoSideCalib& f = servo[m][kForward];
    const ServoSideCalib& b = servo[m][kBackward];
    if (!detail::sideOk(f) || !detail::sideOk(b)) return 2;
    // Forward and backward of one motor lie on opposite pulse sides and turn the robot opposite ways.
    if ((f.topPulseUs > f.stopPulseUs) == (b.topPulseUs > b.stopPulseUs)) return 3;  // tops off stop (sideOk)
    if (((detail::floatBits(f.topRateRadS) ^ detail::floatBits(b.topRateRadS)) >> 31) == 0) return 4;
  }
  // A rule this library knows: the last TuningRule value (update when control appends one). Not
  // tuningConstants(), whose table avr-gcc keeps in RAM.
  if (pidRule > uint8_t(TuningRule::ZieglerNicholsP)) return 10;
  for (uint8_t d = 0; d < 2; ++d) {
    const uint8_t n = speedPointCount[d];
    if (n < 1 || n > kSpeedPointsMax) return 11;
    for (uint8_t i = 0; i < n; ++i) {
      const SpeedPoint& p = speed[d][i];
      if (!detail::finiteIn(p.commandRadS, 1e-3f, 20.0f) || !detail::finiteIn(p.speedCmS, 1e-3f, 200.0f)) return 12;
      if (i > 0 && !(p.commandRadS > speed[d][i - 1].commandRadS)) return 13;
    }
  }
  return kNoProblem;
}

}  // namespace encoderless

#endif  // ENCODERLESS_CALIB_CALIBRATION_RECORD_H
