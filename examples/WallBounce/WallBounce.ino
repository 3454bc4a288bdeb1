// WallBounce: the wall-bounce search of the thesis's odor-search experiments. The robot drives
// straight ahead at a constant speed, heading held by the gyro, until the IR ranger sees a wall
// closer than 15 cm; then it turns away on the spot by a random angle between 90 and 270 deg and
// drives on. The strategy only works if the straight lines stay straight, which is what the
// calibration is for. The loop never blocks: there is room for a gas sensor or a radio in it.
//
// Run SelfCalibrate once first (without a stored calibration the thesis's values are used). Keep
// the robot still for the first 8 s (gyro bias at rest). Serial at 115200 baud prints each bounce.
// Pins as on the GNBot: left servo D7, right servo D6, IR ranger A0.
#include <EEPROM.h>
#include <Servo.h>
#include <Encoderless.h>

using namespace encoderless;

const float kSpeedCmS = 5.0f;
const float kWallCm = 15.0f;    // the body is about 7 cm in front of the axle, the sensor 5 cm
const float kArenaCm = 400.0f;  // the thesis's arena: 4 m x 4 m
// A wall met at a grazing angle may send no echo back to the IR ranger, and the robot would push
// against it for ever: a leg that lasts longer than 1.5 arena widths ends with a bounce as well.
const float kMaxLegS = 1.5f * kArenaCm / kSpeedCmS;

ArduinoRobot<Servo> robot(7, 6, A0);  // left servo pin, right servo pin, IR pin
EepromStorage eeprom;
CalibrationStore<EepromStorage> store(eeprom);

bool turning = false;
uint16_t bounces = 0;

void setup() {
  Serial.begin(115200);
  const Status g = robot.begin();
  if (g != Status::Ok) {
    Serial.print(F("MPU6050: "));
    Serial.println(toString(g));
    while (true) {}
  }
  CalibrationRecord calib;
  if (store.load(calib) != Status::Ok || robot.apply(calib) != Status::Ok) {
    Serial.println(F("no calibration stored: run SelfCalibrate first; using the thesis defaults"));
    calib.setDefaults();  // in place: a second record would not fit an Uno's stack
    robot.apply(calib);
  }
  randomSeed(analogRead(A1));  // an unconnected pin's noise: each robot searches differently

  Serial.println(F("gyro at rest: keep the robot still"));
  robot.imu.calibrateAtRest(micros());
  while (robot.imu.isCalibrating()) robot.update();
  robot.motion.begin(micros(), robot.yawDeg());
  robot.motion.drive(kSpeedCmS, 0.0f, kMaxLegS);  // straight on until stopped, or the leg ran out
}

void loop() {
  const Status s = robot.update();  // gyro, IR ranger and planner; returns at once
  if (s == Status::Stalled || s == Status::Timeout) {
    Serial.print(F("turn failed: "));
    Serial.println(toString(s));
  }
  if (!turning) {
    // A wall ahead: in range and close, or so close the sensor folds back.
    const Status ir = robot.ir.status();
    const bool wall = (ir == Status::Ok && robot.ir.distanceCm() < kWallCm) || ir == Status::TooClose;
    if (wall || robot.motion.isDone()) {
      const int16_t deg = int16_t(random(90, 271));
      robot.motion.stop();
      robot.motion.turn(float(deg));
      turning = true;
      Serial.print(F("bounce "));
      Serial.print(++bounces);
      Serial.print(F(": turning "));
      Serial.print(deg);
      Serial.println(F(" deg"));
    }
  } else if (robot.motion.isDone()) {
    robot.motion.drive(kSpeedCmS, 0.0f, kMaxLegS);
    turning = false;
  }
}
