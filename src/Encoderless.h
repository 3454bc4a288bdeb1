// Encoderless: the one header a sketch includes. It pulls in every component of the library and,
// on an Arduino build, the adapters that bind them to Wire, Servo, analogRead, EEPROM and micros().
// Components are plain C++ and can also be included one by one (encoderless/<dir>/<file>.h).
#ifndef ENCODERLESS_H
#define ENCODERLESS_H

// Library version; kept equal to library.properties and library.json by extras/tools/check-library.
#define ENCODERLESS_VERSION_MAJOR 0
#define ENCODERLESS_VERSION_MINOR 1
#define ENCODERLESS_VERSION_PATCH 0
#define ENCODERLESS_VERSION_STRING "0.1.0"
/// One number for preprocessor comparisons: 10000 * major + 100 * minor + patch.
#define ENCODERLESS_VERSION \
  (ENCODERLESS_VERSION_MAJOR * 10000L + ENCODERLESS_VERSION_MINOR * 100L + ENCODERLESS_VERSION_PATCH)

// Components: one line each, in dependency order.
#include "encoderless/core/core.h"
#include "encoderless/imu/imu.h"
#include "encoderless/motor/motor.h"
#include "encoderless/control/pid.h"
#include "encoderless/control/relay_autotuner.h"
#include "encoderless/control/tuning_rules.h"
#include "encoderless/control/ultimate_gain_search.h"
#include "encoderless/sense/sense.h"
#include "encoderless/motion/motion.h"
#include "encoderless/calib/calibration_record.h"
#include "encoderless/calib/calibration_store.h"
#include "encoderless/calib/calibration_report.h"
#include "encoderless/calib/self_calibration.h"
#include "encoderless/robot.h"

// Arduino adapters, only on an Arduino build (the host tests and the simulator use fakes or models
// instead).
#if defined(ARDUINO)
#include "encoderless/arduino/arduino.h"
#include "encoderless/arduino/arduino_robot.h"
#endif

namespace encoderless {

/// The library version as text, e.g. "0.1.0" (in flash on AVR; prints with Serial.print).
inline FlashStr versionString() { return ENCODERLESS_FSTR(ENCODERLESS_VERSION_STRING); }

}  // namespace encoderless

#endif  // ENCODERLESS_H
