#include "robot_board_factory.h"

#include "robot_config.h"

namespace firmware {

bool makeRobot(const std::string& robotFile, uint32_t seed, RobotSetup* out, std::string* err) {
  try {
    sim::RobotConfig cfg = sim::loadRobotFile(robotFile);
    // The harness hands each measured pulse to the servo models at its falling edge
    // (Board::servoPulse): they act on it then and make no frames of their own.
    out->world.reset(new sim::World(cfg, seed));
    out->board.reset(new sim::RobotBoard(*out->world));
    return true;
  } catch (const std::exception& e) {
    *err = e.what();
    return false;
  }
}

}  // namespace firmware
