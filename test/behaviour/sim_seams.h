// The library's hardware seams onto the virtual robot's world, for behaviour tests that drive
// library components directly (no Arduino runtime): servos write into the world's servo models,
// the analog input reads the world's Sharp IR ADC, the gyro sits on the world's I2C bus.
#ifndef ENCODERLESS_TEST_SIM_SEAMS_H
#define ENCODERLESS_TEST_SIM_SEAMS_H

#include <stdint.h>

#include <string>

#include "robot_config.h"
#include "world.h"

namespace simseams {

/// ServoOutput seam onto one servo of the world.
struct SimServo {
  sim::World* world;
  sim::Side side;
  bool on = false;
  bool disconnected = false;  ///< fault: pulses go nowhere (a dead or unplugged servo)
  void writeMicroseconds(uint16_t us) {
    on = true;
    if (!disconnected) world->servoWrite(side, us);
  }
  void stop() {
    on = false;
    world->servoStop(side);
  }
  bool active() const { return on; }
};

/// AnalogInput seam onto the world's IR ranger (10-bit, 5 V).
struct SimAnalog {
  sim::World* world;
  uint16_t readRaw() { return world->irAdc(); }
  uint16_t maxRaw() const { return 1023; }
  float referenceVolts() const { return 5.0f; }
};

/// A robot file of the simulator by name ("gnbot", "foam", ...).
inline sim::RobotConfig robotFile(const std::string& name) {
  return sim::loadRobotFile(std::string(EL_SIM_DIR) + "/robots/" + name + ".robot");
}

}  // namespace simseams

#endif  // ENCODERLESS_TEST_SIM_SEAMS_H
