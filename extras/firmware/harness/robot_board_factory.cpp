#include "robot_board_factory.h"

#include "robot_config.h"

namespace firmware {

bool makeRobot(const std::string& robotFile, uint32_t seed, RobotSetup* out, std::string* err) {
  try {
    sim::RobotConfig cfg = sim::loadRobotFile(robotFile);
    // The servo models latch a new width at their own 20 ms frames, which stand for the Servo
    // library's frames in the native runtime. Here the frames are the AVR's real ones: the harness
    // hands over each pulse at its falling edge, and the servo must act on it then (within one
    // world step), not wait for a modelled frame on top.
    for (sim::ServoParams* sp : {&cfg.left, &cfg.right}) {
      sp->framePeriodMs = cfg.stepUs / 1000.0;
      sp->framePhaseMs = 0.0;
    }
    out->world.reset(new sim::World(cfg, seed));
    out->board.reset(new sim::RobotBoard(*out->world));
    return true;
  } catch (const std::exception& e) {
    *err = e.what();
    return false;
  }
}

}  // namespace firmware
