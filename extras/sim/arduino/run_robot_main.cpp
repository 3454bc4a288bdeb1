// Runs the linked sketch on the virtual robot: sim::RobotBoard over a sim::World built from a
// robot file, optionally with a wall in front of it or an arena around it, and writes the robot's
// final pose. Usage: SKETCH_BINARY [options]; see --help.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <string>

#include "robot_board.h"
#include "robot_config.h"
#include "runner.h"
#include "world.h"

#ifndef EL_SIM_DIR
#define EL_SIM_DIR "extras/sim"
#endif

int main(int argc, char** argv) {
  setvbuf(stdout, nullptr, _IOLBF, 0);
  arduino_sim::CommonOptions o;
  std::string robotFile = std::string(EL_SIM_DIR) + "/robots/gnbot.robot";
  uint32_t seed = 0;
  double wallCm = -1, arenaCm = -1;
  bool button = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (arduino_sim::parseCommon(i, argc, argv, o)) continue;
    if (a == "--robot" && i + 1 < argc) robotFile = argv[++i];
    else if (a == "--seed" && i + 1 < argc) seed = uint32_t(strtoul(argv[++i], nullptr, 10));
    else if (a == "--wall-cm" && i + 1 < argc) wallCm = atof(argv[++i]);
    else if (a == "--arena-cm" && i + 1 < argc) arenaCm = atof(argv[++i]);
    else if (a == "--button") button = true;
    else {
      fprintf(stderr,
              "usage: %s [options]\n%s"
              "  --robot FILE       robot description (default %s/robots/gnbot.robot)\n"
              "  --seed N           noise seed (default: the robot file's)\n"
              "  --wall-cm D        a wall across the robot's path, D cm in front of the IR sensor\n"
              "  --arena-cm W       a W x W cm arena of walls centred on the start position\n"
              "  --button           the button is held down from power-up\n",
              argv[0], arduino_sim::commonUsage(), EL_SIM_DIR);
      return a == "--help" ? 0 : 64;
    }
  }
  try {
    const sim::RobotConfig cfg = sim::loadRobotFile(robotFile);
    sim::World world(cfg, seed);
    const sim::Pose p = world.pose();
    const double c = cos(p.headingRad), s = sin(p.headingRad);
    if (wallCm > 0) {
      // The sensor face in the world, then a 4 m wall perpendicular to the heading D cm ahead.
      const double sx = p.xCm + c * cfg.ir.mountXCm - s * cfg.ir.mountYCm;
      const double sy = p.yCm + s * cfg.ir.mountXCm + c * cfg.ir.mountYCm;
      const double wx = sx + c * wallCm, wy = sy + s * wallCm;
      world.addWall({wx - s * 200, wy + c * 200}, {wx + s * 200, wy - c * 200});
    }
    if (arenaCm > 0) world.addArena(p.xCm - arenaCm / 2, p.yCm - arenaCm / 2, p.xCm + arenaCm / 2, p.yCm + arenaCm / 2);
    sim::RobotBoard board(world);
    board.setEchoSerial(!o.quiet);
    board.setButtonPressed(button);
    const int rc = arduino_sim::runAndReport(board, o, "run_sketch(robot)");
    const sim::Pose e = world.pose();
    fprintf(stderr, "run_sketch(robot): robot %s: pose x=%.2f cm y=%.2f cm heading=%.2f deg, path %.1f cm\n",
            cfg.name.c_str(), e.xCm, e.yCm, e.headingRad * 180.0 / M_PI, world.pathLengthCm());
    return rc;
  } catch (const sim::RobotFileError& e) {
    fprintf(stderr, "run_sketch(robot): %s\n", e.what());
    return 2;
  }
}
