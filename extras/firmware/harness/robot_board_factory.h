// The virtual robot of extras/sim (sim::World + sim::RobotBoard) for the firmware harness, built from
// a robot description file. Host-only (C++17).
#ifndef ENCODERLESS_FIRMWARE_ROBOT_BOARD_FACTORY_H
#define ENCODERLESS_FIRMWARE_ROBOT_BOARD_FACTORY_H

#include <stdint.h>

#include <memory>
#include <string>

#include "recorder.h"
#include "robot_board.h"
#include "world.h"

namespace firmware {

struct RobotSetup {
  std::unique_ptr<sim::World> world;
  std::unique_ptr<sim::RobotBoard> board;
  sim::TruthRecorder truth;
};

/// Loads the robot file (seed 0 = the file's own seed) and builds its world and board, with the
/// servo models latching every world step (the firmware's own pulses make the frames); on failure
/// returns false with the reason in *err.
bool makeRobot(const std::string& robotFile, uint32_t seed, RobotSetup* out, std::string* err);

}  // namespace firmware

#endif  // ENCODERLESS_FIRMWARE_ROBOT_BOARD_FACTORY_H
