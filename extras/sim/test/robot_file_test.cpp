// Robot description files: parsing, includes, tables, and errors that name file and line.
#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "recorder.h"
#include "robot_config.h"
#include "world.h"

using namespace sim;

namespace {

std::string errorOf(const std::string& text, const std::string& baseDir = ".") {
  try {
    RobotConfig c;
    parseRobotText(text, "test.robot", baseDir, c);
  } catch (const RobotFileError& e) {
    return e.what();
  }
  return "";
}

std::string robots() { return std::string(EL_SIM_DIR) + "/robots"; }

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream f(path.c_str());
  f << text;
}

}  // namespace

TEST_CASE("keys, comments, blank lines, hex numbers and the both-servo prefix") {
  RobotConfig c;
  parseRobotText(
      "# a robot\n"
      "name tiny   # trailing comment\n"
      "\n"
      "wheel.separation_cm 12.5\n"
      "wheel.left_radius_cm 2\n"
      "servo.both.lag_ms 40\n"
      "servo.right.mount -1\n"
      "gyro.address 0x69\n"
      "gyro.bias_dps 1 -2 3.5\n"
      "pins.left_servo 9\n",
      "t", ".", c);
  CHECK(c.name == "tiny");
  CHECK(c.separationCm == 12.5);
  CHECK(c.leftWheelRadiusCm == 2);
  CHECK(c.rightWheelRadiusCm == 3.4);  // default kept
  CHECK(c.left.lagMs == 40);
  CHECK(c.right.lagMs == 40);
  CHECK(c.left.mount == 1);
  CHECK(c.right.mount == -1);
  CHECK(int(c.gyro.address) == 0x69);
  CHECK(c.gyro.biasDps[2] == 3.5);
  CHECK(int(c.pins.leftServo) == 9);
}

TEST_CASE("errors say file, line and what is wrong") {
  CHECK(errorOf("name a\nwheel.separaton_cm 9\n") == "test.robot:2: unknown key 'wheel.separaton_cm'");
  CHECK(errorOf("\n\nwheel.separation_cm nine\n") == "test.robot:3: 'wheel.separation_cm' expects a number, got 'nine'");
  CHECK(errorOf("wheel.separation_cm 9 10\n") == "test.robot:1: 'wheel.separation_cm' takes 1 value(s), got 2");
  CHECK(errorOf("wheel.separation_cm -3\n").find("test.robot:1: 'wheel.separation_cm' value -3 is outside") == 0);
  CHECK(errorOf("servo.left.mount 0\n") == "test.robot:1: mount must be 1 or -1");
  CHECK(errorOf("servo.left.dead_band_us 1500 1400\n") == "test.robot:1: dead band high edge is below the low edge");
  CHECK(errorOf("gyro.bias_dps 1 2\n") == "test.robot:1: 'gyro.bias_dps' takes 3 value(s), got 2");
  CHECK(errorOf("servo.left.units furlongs\n").find("test.robot:1: units must be") == 0);
  CHECK(errorOf("include nowhere.robot\n").find("test.robot:1: cannot open included file") == 0);
  CHECK(errorOf("servo.left.table nowhere.csv\n").find("test.robot:1: cannot read table") == 0);
  CHECK(errorOf("pins.ir_channel 16\n").find("test.robot:1:") == 0);
}

TEST_CASE("tables: columns and row filter are checked; data files may carry # comment lines") {
  const std::string dir = EL_OUT_DIR;
  std::remove((dir + "/t.csv").c_str());
  REQUIRE(makeDirs(dir));
  writeFile(dir + "/t.csv",
            "# a comment line before the header\n"
            "motor,pulse_us,rate\n"
            "# and one between rows\n"
            "a,1500,0\n"
            "a,1000,2\n"
            "b,1000,9\n"
            "a,2000,-2\n");
  RobotConfig c;
  parseRobotText("servo.left.table t.csv pulse_us rate motor=a\n", "x.robot", dir, c);
  REQUIRE(c.left.useTable);
  REQUIRE(c.left.tablePulseUs.size() == 3);
  CHECK(c.left.tablePulseUs[0] == 1000);  // sorted
  CHECK(c.left.tableRate[0] == 2);
  CHECK(c.left.tableRate[2] == -2);
  CHECK(errorOf("servo.left.table t.csv pulse_us speed\n", dir) == "test.robot:1: table '" + dir + "/t.csv' has no column 'speed'");
  CHECK(errorOf("servo.left.table t.csv pulse_us rate motor\n", dir).find("column=value") != std::string::npos);
  writeFile(dir + "/bad.csv", "pulse_us,rate\n1000,2\n1100,x\n");
  CHECK(errorOf("servo.left.table bad.csv pulse_us rate\n", dir).find("row 2 column 'rate': not a number 'x'") !=
        std::string::npos);
}

TEST_CASE("include: later lines override the included file; paths are relative to each file") {
  const std::string dir = EL_OUT_DIR;
  REQUIRE(makeDirs(dir));
  writeFile(dir + "/base.robot", "name base\nwheel.separation_cm 8\nservo.both.lag_ms 30\n");
  writeFile(dir + "/child.robot", "include base.robot\nname child\nwheel.separation_cm 11\n");
  const RobotConfig c = loadRobotFile(dir + "/child.robot");
  CHECK(c.name == "child");
  CHECK(c.separationCm == 11);
  CHECK(c.left.lagMs == 30);
  writeFile(dir + "/loop.robot", "include loop.robot\n");
  CHECK_THROWS_WITH_AS(loadRobotFile(dir + "/loop.robot"), doctest::Contains("nested too deeply"), RobotFileError);
}

TEST_CASE("every shipped robot file loads and builds a world") {
  for (const char* n : {"gnbot", "equal_wheels", "bigger_left_wheel", "bigger_right_wheel", "foam", "ir_robot1",
                        "ir_robot2", "ir_sensor_a"}) {
    CAPTURE(n);
    const RobotConfig c = loadRobotFile(robots() + "/" + n + ".robot");
    CHECK(c.name == n);
    World w(c, 1);
    w.servoWrite(Side::Left, 1300);
    w.advanceBy(500000);
    CHECK(w.yawRateRadS() != 0.0);
  }
  const RobotConfig g = loadRobotFile(robots() + "/gnbot.robot");
  CHECK(g.left.useTable);
  CHECK(g.left.tablePulseUs.size() == 334);
  CHECK(int(g.pins.leftServo) == 7);
  CHECK(int(g.pins.rightServo) == 6);
  CHECK(int(g.pins.irChannel) == 0);
  CHECK(int(g.pins.button) == 12);
  CHECK(int(g.gyro.address) == 0x68);
  CHECK(describe(g).find("robot gnbot") == 0);
}

TEST_CASE("gnbot: same pulse, mirrored servos: the wheels turn opposite ways, the pivots the same way") {
  World w(loadRobotFile(robots() + "/gnbot.robot"), 1);
  CHECK(w.servo(Side::Left).steadyWheelRadS(1300) > 0);   // left forward
  CHECK(w.servo(Side::Right).steadyWheelRadS(1300) < 0);  // right backward
  w.servoWrite(Side::Left, 1300);
  w.advanceBy(1000000);
  const double leftOnly = w.yawRateRadS();
  w.servoStop(Side::Left);
  w.servoWrite(Side::Right, 1300);
  w.advanceBy(1000000);
  const double rightOnly = w.yawRateRadS();
  // Data (clockwise positive): both about +1.15 rad/s at 1300 us; CCW-positive world: both negative.
  CHECK(leftOnly == doctest::Approx(-1.16).epsilon(0.06));
  CHECK(rightOnly == doctest::Approx(-1.14).epsilon(0.06));
}
