// `sim_bench`: how fast the virtual robot runs. Prints simulated seconds per wall-clock second for
// the world with every model on (both servos, IR ranger, MPU6050 register model, 1 kHz steps), a
// robot wandering in a 4 m x 4 m arena, and the same through sim::RobotBoard with a firmware-like
// load (IR read every 10 ms, a 14-byte I2C burst every 5 ms). The target is >= 1000x real time.
//   sim_bench [--robot FILE] [--seconds N]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "robot_board.h"
#include "robot_config.h"
#include "world.h"

namespace {

struct Lcg {
  uint32_t s = 12345;
  uint32_t next() { return s = s * 1664525u + 1013904223u; }
};

double runWorld(const sim::RobotConfig& robot, double seconds, bool imu, bool board, uint64_t* checksum) {
  sim::World w(robot, 7);
  w.setImuEnabled(imu);
  w.addArena(-200, -200, 200, 200);
  sim::RobotBoard b(w);
  Lcg r;
  const uint64_t end = uint64_t(seconds * 1e6);
  uint8_t buf[14];
  uint64_t sum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (uint64_t t = 0; t < end; t += 5000) {
    if (t % 500000 == 0) {  // new wheel commands twice a second
      w.servoWrite(sim::Side::Left, uint16_t(1300 + r.next() % 400));
      w.servoWrite(sim::Side::Right, uint16_t(1300 + r.next() % 400));
    }
    if (board) {
      b.advanceTo(t + 5000);
      b.i2c().read(robot.gyro.address, 0x3B, buf, 14);
      sum += buf[13];
      if (t % 10000 == 0) sum += b.analogRead(robot.pins.irChannel);
    } else {
      w.advanceTo(t + 5000);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum += uint64_t(w.pose().xCm * 1000);
  *checksum += sum;
  return seconds / wall;
}

}  // namespace

int main(int argc, char** argv) {
  std::string robotPath = std::string(EL_SIM_DIR) + "/robots/gnbot.robot";
  double seconds = 600;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--robot") && i + 1 < argc) robotPath = argv[++i];
    else if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::atof(argv[++i]);
    else {
      std::printf("usage: sim_bench [--robot FILE] [--seconds N]\n");
      return 2;
    }
  }
  sim::RobotConfig robot;
  try {
    robot = sim::loadRobotFile(robotPath);
  } catch (const std::exception& e) {
    std::printf("sim_bench: %s\n", e.what());
    return 1;
  }
  uint64_t ck = 0;
  const double base = runWorld(robot, seconds, false, false, &ck);
  const double all = runWorld(robot, seconds, true, false, &ck);
  const double brd = runWorld(robot, seconds, true, true, &ck);
  std::printf("sim_bench: robot %s, %.0f simulated s per run, step %u us\n", robot.name.c_str(), seconds, robot.stepUs);
  std::printf("  world, servos + IR (no MPU6050)        %9.0f x real time\n", base);
  std::printf("  world, all models on (servos, IR, MPU) %9.0f x real time\n", all);
  std::printf("  RobotBoard, all models + firmware load %9.0f x real time\n", brd);
  std::printf("sim_bench: %.0f simulated seconds per wall-clock second with all models on (target >= 1000) %s\n", all,
              all >= 1000 ? "OK" : "BELOW TARGET");
  std::printf("(checksum %llu)\n", (unsigned long long)(ck % 1000000));
  return 0;
}
