// DriveSquare: the thesis's square test. The robot drives a 30 cm square at 5 cm/s (four times:
// 30 cm straight ahead, then 90 deg to the left on the spot) and prints how the motion ended and
// its final heading. Distances come from the speed model SelfCalibrate stored in EEPROM; headings
// from the gyro, absolute, so the square closes even if one turn is a little off.
//
// Run SelfCalibrate once first; without a stored calibration the thesis's values are used, which
// fit a GNBot only roughly. Keep the robot still for the first 8 s (gyro bias at rest). Press the
// button to drive another square. Serial at 115200 baud.
// Pins as on the GNBot: left servo D7, right servo D6, IR ranger A0, button D12 (to ground).
#include <EEPROM.h>
#include <Servo.h>
#include <Encoderless.h>

using namespace encoderless;

const uint8_t kButtonPin = 12;
const float kSideCm = 30.0f;
const float kSpeedCmS = 5.0f;

ArduinoRobot<Servo> robot(7, 6, A0);  // left servo pin, right servo pin, IR pin
EepromStorage eeprom;
CalibrationStore<EepromStorage> store(eeprom);

void driveSquare() {
  robot.motion.square(kSideCm, kSpeedCmS);  // queues the square (its 8 segments) and returns at once
  const Status s = robot.waitForMotion();    // bounded: every segment has a timeout
  Serial.print(F("square: "));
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
  robot.motion.begin(micros(), robot.yawDeg());  // the heading now is the first side's
  driveSquare();
}

void loop() {
  robot.update();  // keeps the gyro (and its bias) up to date while waiting
  if (digitalRead(kButtonPin) == LOW) driveSquare();
}
