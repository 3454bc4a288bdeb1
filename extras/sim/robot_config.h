// A simulated robot as read from a robot description file (extras/sim/robots/README.md documents
// the format): geometry, the two servos, the ground surface, the IR ranger, the gyro and the pins.
// Host-only (C++17).
#ifndef ENCODERLESS_SIM_ROBOT_CONFIG_H
#define ENCODERLESS_SIM_ROBOT_CONFIG_H

#include <stdint.h>

#include <stdexcept>
#include <string>

#include "models/mpu6050_model.h"
#include "models/servo_model.h"
#include "models/sharp_ir_model.h"

namespace sim {

struct SurfaceParams {
  std::string name = "table";
  double speedFactor = 1.0;    // every wheel's ground speed = rim speed x this
  double forwardFactor = 1.0;  // the robot's linear speed x this when it moves forward...
  double backwardFactor = 1.0; // ...or x this backward (caster/friction asymmetry; yaw untouched)
  double slip = 0.0;           // relative std of each wheel's random ground-speed error
  double slipTimeS = 0.5;      // correlation time of that error
};

struct RobotPins {
  uint8_t leftServo = 7, rightServo = 6;  // GNBot: Servo1 = left = D7, Servo2 = right = D6
  uint8_t irChannel = 0;                  // analog channel (A0 = 0)
  uint8_t button = 12;                    // active low, pull-up
};

struct RobotConfig {
  std::string name = "robot";
  std::string sourcePath;         // the file it was read from ("" if built in code)
  uint32_t seed = 1;              // noise seed (the command line's --seed overrides it)
  uint32_t stepUs = 1000;         // world step (1 kHz)
  double leftWheelRadiusCm = 3.4, rightWheelRadiusCm = 3.4;
  double separationCm = 9.0;      // between the wheels' ground contacts
  double bodyRadiusCm = 7.0;      // collision circle around the axle centre
  double casterXCm = -5.0;        // caster position (behind the axle: negative)
  double casterFlipDeg = 0.0;     // heading kick when the caster swivels on a direction reversal
  ServoParams left, right;
  SurfaceParams surface;
  SharpIrParams ir;
  bool gyroEnabled = true;
  Mpu6050Params gyro;
  RobotPins pins;
  double startXCm = 0, startYCm = 0, startHeadingDeg = 0;
};

/// A robot file could not be read; what() is "file:line: message".
class RobotFileError : public std::runtime_error {
 public:
  explicit RobotFileError(const std::string& m) : std::runtime_error(m) {}
};

/// Reads a robot file (with its includes and tables). Throws RobotFileError.
RobotConfig loadRobotFile(const std::string& path);
/// Parses robot-file text into cfg (on top of what cfg holds). `name` is used in messages;
/// relative paths (include, tables) are resolved against baseDir. Throws RobotFileError.
void parseRobotText(const std::string& text, const std::string& name, const std::string& baseDir,
                    RobotConfig& cfg, int depth = 0);
/// A short human-readable summary (one line per part).
std::string describe(const RobotConfig& cfg);

}  // namespace sim

#endif  // ENCODERLESS_SIM_ROBOT_CONFIG_H
