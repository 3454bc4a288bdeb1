// Sketches run by the native runtime in the virtual robot (sim::RobotBoard over sim::World, the
// default gnbot robot file): the unchanged HelloEncoderless and YawStepResponse examples, and the
// plain Wire/Servo/EEPROM test sketch talking to the MPU6050 register model and moving a wheel.
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>
#include <math.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "arduino_sim.h"
#include "robot_board.h"
#include "robot_config.h"
#include "world.h"
// Everything the sketches include, at global scope, before the sketches.
#include <Arduino.h>
#include <EEPROM.h>
#include <Encoderless.h>
#include <Servo.h>
#include <Wire.h>

namespace hello {
#include "../../../../examples/HelloEncoderless/HelloEncoderless.ino"
}
namespace wse {
#include "sketches/WireServoEeprom/WireServoEeprom.ino"
}
namespace yaw {
#include "../../../../examples/YawStepResponse/YawStepResponse.ino"
}

namespace {
const std::string kRobot = std::string(EL_SIM_DIR) + "/robots/gnbot.robot";
}

TEST_CASE("HelloEncoderless in the virtual robot") {
  const sim::RobotConfig cfg = sim::loadRobotFile(kRobot);
  sim::World world(cfg);
  sim::RobotBoard board(world);
  arduino_sim::RunOptions o;
  o.seconds = 2.5;
  const arduino_sim::RunResult r = arduino_sim::run(board, hello::setup, hello::loop, o);
  CHECK(r.timeLimit);
  CHECK(world.nowUs() == 2500000u);  // the world was stepped to the end of the run
  CHECK(board.serialOutput() == std::string("Encoderless ") + ENCODERLESS_VERSION_STRING + "\r\n" + "Encoderless " +
                                    ENCODERLESS_VERSION_STRING + "\r\nEncoderless " + ENCODERLESS_VERSION_STRING + "\r\n");
}

TEST_CASE("a plain Wire/Servo/EEPROM sketch reads the MPU6050 model and turns the robot with one wheel") {
  const sim::RobotConfig cfg = sim::loadRobotFile(kRobot);
  REQUIRE(cfg.pins.leftServo == 7);  // the sketch drives pin 7
  sim::World world(cfg);
  sim::RobotBoard board(world);
  arduino_sim::RunOptions o;
  o.seconds = 3.0;
  arduino_sim::run(board, wse::setup, wse::loop, o);
  const std::string out = board.serialOutput();
  CHECK(out.find("WHO_AM_I err=0 n=1 value=0x68\r\n") != std::string::npos);
  CHECK(out.find("boot 1\r\n") != std::string::npos);
  // Only the left wheel turns (1300..1700 µs, mostly outside the dead band): the robot pivots.
  CHECK(fabs(world.pose().headingRad) > 0.2);
  CHECK(world.pathLengthCm() > 1.0);
  CHECK(board.lastPulseUs(7) >= 1290);
  CHECK(board.lastPulseUs(6) == 0);
  CHECK(board.strayServoWrites() == 0u);
  // The EEPROM survives a power cycle through the board's file.
  const std::string path = std::string(EL_OUT_DIR) + "/robot_eeprom.bin";
  std::filesystem::create_directories(EL_OUT_DIR);
  REQUIRE(board.saveEeprom(path));
  sim::World world2(cfg);
  sim::RobotBoard board2(world2);
  REQUIRE(board2.loadEeprom(path));
  arduino_sim::run(board2, wse::setup, wse::loop, o);
  CHECK(board2.serialOutput().find("boot 2\r\n") != std::string::npos);
}

TEST_CASE("YawStepResponse (unchanged example) follows its first 90 degree step in the virtual robot") {
  const sim::RobotConfig cfg = sim::loadRobotFile(kRobot);
  sim::World world(cfg);
  sim::RobotBoard board(world);
  arduino_sim::RunOptions o;
  o.seconds = 25;
  const arduino_sim::RunResult r = arduino_sim::run(board, yaw::setup, yaw::loop, o);
  CHECK(r.timeLimit);
  // Parse "target:T,heading:H,rate_dps:R" lines; find the first 90 deg phase and its end.
  std::istringstream in(board.serialOutput());
  std::string line;
  int lines = 0, in90 = 0, near90 = 0;
  while (std::getline(in, line)) {
    float t, h, rate;
    if (sscanf(line.c_str(), "target:%f,heading:%f,rate_dps:%f", &t, &h, &rate) != 3) continue;
    ++lines;
    if (t == 90.0f) {
      ++in90;
      if (fabsf(h - 90.0f) < 10.0f) ++near90;
    }
  }
  INFO("output lines: " << lines);
  CHECK(lines > 1000);   // 100 Hz for most of the run
  CHECK(in90 > 300);     // a whole 4 s phase at 90
  CHECK(near90 > in90 / 2);  // it gets there and stays for most of the phase
}
