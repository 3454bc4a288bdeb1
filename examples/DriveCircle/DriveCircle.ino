// DriveCircle: the thesis's circle test. The robot drives a circle of 30 cm diameter at 5 cm/s to
// the left, as one arc: the heading target turns through 360 deg along the pi x 30 cm of path, and
// the gyro makes the robot follow it. It then prints how the motion ended and its final heading.
// Distances come from the speed model SelfCalibrate stored in EEPROM.
//
// Run SelfCalibrate once first; without a stored calibration the thesis's values are used, which
// fit a GNBot only roughly. Keep the robot still for the first 8 s (gyro bias at rest). Press the
// button to drive another circle. Serial at 115200 baud.
// Pins as on the GNBot: left servo D7, right servo D6, IR ranger A0, button D12 (to ground).
#include <EEPROM.h>
#include <Servo.h>
#include <Encoderless.h>

using namespace encoderless;

const uint8_t kButtonPin = 12;
const float kDiameterCm = 30.0f;  // negative: a circle to the right
const float kSpeedCmS = 5.0f;

ArduinoRobot<Servo> robot(7, 6, A0);  // left servo pin, right servo pin, IR pin
EepromStorage eeprom;
CalibrationStore<EepromStorage> store(eeprom);

void driveCircle() {
  robot.motion.circle(kDiameterCm, kSpeedCmS);  // queues one arc and returns at once
  const Status s = robot.waitForMotion();        // bounded by the arc's timeout
  Serial.print(F("circle: "));
  Serial.print(toString(s));
  Serial.print(F(", heading "));
  Serial.print(lroundf(robot.yawDeg()));  // whole degrees (printing a float costs flash)
  Serial.print(F(" deg (target "));
  Serial.print(lroundf(robot.motion.targetHeadingDeg()));
  Serial.println(F(")"));
}

void setup() {
  Serial.begin(115200);
  pinMode(kButtonPin, INPUT_PULLUP);
  const Status g = robot.begin();
  if (g != Status::Ok) {
    Serial.print(F("MPU6050: "));
    Serial.println(toString(g));
    while (true) {}
  }
  CalibrationRecord calib;
  Status c = store.load(calib);                 // Empty, Corrupt or OldVersion if there is none
  if (c == Status::Ok) c = robot.apply(calib);  // InvalidArgument if it is not plausible
  if (c != Status::Ok) {
    Serial.print(F("no calibration stored ("));
    Serial.print(toString(c));
    Serial.println(F("): run SelfCalibrate first; using the thesis defaults"));
    calib.setDefaults();  // in place: a second record would not fit an Uno's stack
    robot.apply(calib);
  }

  // The stored gyro bias is from the calibration day: measure it again at rest.
  Serial.println(F("gyro at rest: keep the robot still"));
  robot.imu.calibrateAtRest(micros());
  while (robot.imu.isCalibrating()) robot.update();
  robot.motion.begin(micros(), robot.yawDeg());  // start the circle along the heading now
  driveCircle();
}

void loop() {
  robot.update();  // keeps the gyro (and its bias) up to date while waiting
  if (digitalRead(kButtonPin) == LOW) driveCircle();
}
