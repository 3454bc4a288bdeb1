// sim::RobotBoard: the Board contract on the virtual robot.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "robot_board.h"
#include "recorder.h"
#include "robot_config.h"

using namespace sim;

namespace {
RobotConfig gnbot() { return loadRobotFile(std::string(EL_SIM_DIR) + "/robots/gnbot.robot"); }
}  // namespace

TEST_CASE("servo pins drive the servos named by the robot file; stray pins do nothing") {
  World w(gnbot(), 1);
  RobotBoard b(w);
  b.servoWrite(7, 1300);  // left
  b.servoWrite(5, 1300);  // nothing there
  b.advanceTo(500000);
  CHECK(w.servo(Side::Left).latchedUs() == 1300);
  CHECK(w.servo(Side::Right).latchedUs() == 0);
  CHECK(b.strayServoWrites() == 1);
  CHECK(b.lastPulseUs(7) == 1300);
  b.servoWrite(6, 1700);
  b.servoStop(7);
  b.advanceTo(1000000);
  CHECK(w.servo(Side::Left).latchedUs() == 0);
  CHECK(w.servo(Side::Right).latchedUs() == 1700);
  CHECK(b.nowUs() == 1000000);
}

TEST_CASE("servo pulses act at once on the servos named by the robot file; the left servo's phase") {
  RobotConfig cfg = gnbot();
  cfg.left.framePhaseMs = 27.5;  // mod its 20 ms frames
  World w(cfg, 1);
  RobotBoard b(w);
  CHECK(b.servoFramePhaseUs() == 7500u);
  b.advanceTo(3400);
  b.servoPulse(7, 1300);  // left, ended now: acts from 3.4 ms, no frame waited for
  b.servoPulse(5, 1300);  // nothing there
  CHECK(b.strayServoWrites() == 1u);
  b.advanceTo(5000);
  CHECK(w.servo(Side::Left).latchedUs() == 1300);
  CHECK(w.servo(Side::Left).wheelRadS() != 0.0);
  CHECK(w.servo(Side::Right).latchedUs() == 0);
  CHECK(b.lastPulseUs(7) == 1300);
  b.servoStop(7);
  b.advanceTo(6000);
  CHECK(w.servo(Side::Left).latchedUs() == 0);
}

TEST_CASE("time advances only when asked, to any microsecond") {
  World w(gnbot(), 1);
  RobotBoard b(w);
  CHECK(b.nowUs() == 0);
  b.advanceTo(1234);
  CHECK(b.nowUs() == 1234);
  b.advanceTo(1000);  // never backwards
  CHECK(b.nowUs() == 1234);
}

TEST_CASE("the IR ranger is on its analog channel; other channels read 0") {
  World w(gnbot(), 1);
  w.addWall({25, -50}, {25, 50});  // sensor 20 cm from the wall
  RobotBoard b(w);
  b.advanceTo(300000);
  const uint16_t raw = b.analogRead(0);
  const double v = raw * 5.0 / 1024;
  CHECK(v == doctest::Approx(20.26 / 20 + 0.187).epsilon(0.1));
  CHECK(b.analogRead(3) == 0);
}

TEST_CASE("button (active low) and other digital inputs") {
  World w(gnbot(), 1);
  RobotBoard b(w);
  CHECK(b.digitalRead(12) == 1);
  b.setButtonPressed(true);
  CHECK(b.digitalRead(12) == 0);
  CHECK(b.digitalRead(3) == 1);
  b.setDigitalInput(3, 0);
  CHECK(b.digitalRead(3) == 0);
}

TEST_CASE("the MPU6050 answers on the I2C bus at 0x68") {
  World w(gnbot(), 1);
  RobotBoard b(w);
  uint8_t who = 0;
  CHECK(int(b.i2c().read(0x68, 0x75, &who, 1)) == int(encoderless::Status::Ok));
  CHECK(who == 0x68);
  CHECK(int(b.i2c().read(0x69, 0x75, &who, 1)) == int(encoderless::Status::BusNack));
}

TEST_CASE("EEPROM: 4096 erased bytes, saved and loaded through a file") {
  World w(gnbot(), 1);
  RobotBoard b(w);
  REQUIRE(b.eepromSize() == 4096);
  CHECK(b.eeprom()[0] == 0xFF);
  CHECK(b.eeprom()[4095] == 0xFF);
  b.eeprom()[20] = 77;
  b.eeprom()[4095] = 1;
  const std::string path = std::string(EL_OUT_DIR) + "/eeprom_test.bin";
  std::remove(path.c_str());
  REQUIRE(makeDirs(EL_OUT_DIR));
  REQUIRE(b.saveEeprom(path));
  World w2(gnbot(), 1);
  RobotBoard c(w2);
  CHECK_FALSE(c.loadEeprom(path + ".missing"));
  CHECK(c.eeprom()[20] == 0xFF);
  REQUIRE(c.loadEeprom(path));
  CHECK(c.eeprom()[20] == 77);
  CHECK(c.eeprom()[4095] == 1);
}

TEST_CASE("serial: output collected, input scripted, -1 when empty") {
  World w(gnbot(), 1);
  RobotBoard b(w);
  b.serialWrite("hello ", 6);
  b.serialWrite("world\n", 6);
  CHECK(b.serialOutput() == "hello world\n");
  CHECK(b.serialRead() == -1);
  b.addSerialInput("s\xff");
  CHECK(b.serialRead() == 's');
  CHECK(b.serialRead() == 0xFF);
  CHECK(b.serialRead() == -1);
}
