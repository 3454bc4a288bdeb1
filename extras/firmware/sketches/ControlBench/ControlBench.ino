// ControlBench: times the library's control update on the AVR for extras/tools/bench. The robot
// (ArduinoRobot: MPU6050 over Wire at 400 kHz, the two servos, the IR ranger, the planner) takes the
// thesis's default calibration, measures the gyro bias at rest, then drives a 20 cm square. Pin 13
// is high exactly while Robot::update() runs, so the firmware harness times every update in CPU
// cycles (--profile-pins 13) and the I2C bus time inside it. Most calls only poll the gyro FIFO;
// in those where the planner ran its controller (its yaw-rate estimate changed: it is updated
// once per control period) pin 11 pulses right after (--step-pin 11). Not an example: a
// measuring sketch.
#include <Servo.h>
#include <Encoderless.h>

using namespace encoderless;

ArduinoRobot<Servo> robot(7, 6, A0);
const uint8_t kMarkPin = 13, kStepPin = 11;
volatile uint8_t* markPort;
volatile uint8_t* stepPort;
uint8_t markMask, stepMask;
uint32_t updates = 0;

void setup() {
  Serial.begin(115200);
  pinMode(kMarkPin, OUTPUT);
  markPort = portOutputRegister(digitalPinToPort(kMarkPin));
  markMask = digitalPinToBitMask(kMarkPin);
  pinMode(kStepPin, OUTPUT);
  stepPort = portOutputRegister(digitalPinToPort(kStepPin));
  stepMask = digitalPinToBitMask(kStepPin);
  if (robot.begin() != Status::Ok) {
    Serial.println(F("bench: no gyro"));
    while (true) {}
  }
  robot.apply(CalibrationRecord::defaults());
  robot.imu.calibrateAtRest(micros());
  while (robot.imu.isCalibrating()) robot.update();
  Serial.print(F("bench: gyro calibration "));
  Serial.println(toString(robot.imu.calibrationStatus()));
  robot.motion.square(20.0f);
  Serial.println(F("bench: square start"));
}

void loop() {
  const float rateBefore = robot.motion.yawRateDps();
  *markPort |= markMask;
  const Status s = robot.update();
  *markPort &= uint8_t(~markMask);
  if (robot.motion.yawRateDps() != rateBefore) {
    *stepPort |= stepMask;
    *stepPort &= uint8_t(~stepMask);
  }
  ++updates;
  if (s != Status::Busy) {
    Serial.print(F("bench: square "));
    Serial.print(toString(s));
    Serial.print(F(", updates "));
    Serial.println(updates);
    Serial.println(F("bench done"));
    while (true) {}
  }
}
