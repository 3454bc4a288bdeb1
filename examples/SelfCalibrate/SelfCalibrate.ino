// SelfCalibrate: the robot calibrates itself in front of a wall with only its gyro and its IR
// ranger, stores the result in EEPROM, and then drives in cm and degrees on Serial commands.
//
// Place the robot 10-40 cm in front of a flat wall, facing it, and press reset. It calibrates when
// nothing valid is stored, or when the button is held at reset; otherwise it loads the stored
// calibration. Then type (115200 baud, end with Enter):
//   s [cm]   square (default 30)       c [cm]   circle of that diameter (30)
//   l [cm]   straight line (100)       t [deg]  turn in place (90)
//   v [cm/s] speed for what follows    w        wall-bounce until x
//   x        stop                      r        recalibrate
// boards: mega
#if defined(FLASHEND) && FLASHEND < 0xFFFF && !defined(SELFCALIBRATE_SIZE_PROBE)
#error "SelfCalibrate needs a board with 64 KB of flash or more (the GNBot's Mega 2560): calibration, planner and report take about 50 KB; an Uno holds DriveSquare, DriveCircle or WallBounce with a stored calibration"
#endif
// 1: calibrate the thesis's way (for comparisons); set with -DSELFCALIBRATE_THESIS=1 or here.
#ifndef SELFCALIBRATE_THESIS
#define SELFCALIBRATE_THESIS 0
#endif
#if SELFCALIBRATE_THESIS
#define ENCODERLESS_WITH_THESIS_MODE 1  // the thesis's steps are left out of AVR builds otherwise
#endif
#include <EEPROM.h>
#include <Servo.h>
#include <Wire.h>
#include <Encoderless.h>

using namespace encoderless;

const uint8_t kLeftServoPin = 7, kRightServoPin = 6, kIrPin = A0, kButtonPin = 12;
typedef ArduinoRobot<Servo> MyRobot;

MyRobot robot(kLeftServoPin, kRightServoPin, kIrPin);
EepromStorage eeprom;
CalibrationStore<EepromStorage> store(eeprom);
CalibrationRecord calibration;
float speedCmS = 5;
bool wallBounce = false;
uint16_t turnSeed = 1;

// The stored calibration, or the thesis's defaults when none is stored or it is not plausible.
Status loadStored() {
  const Status s = store.load(calibration);
  if (s != Status::Ok || !calibration.isPlausible()) calibration.setDefaults();
  return s;
}

void calibrate() {
  SelfCalibration<MyRobot> selfCalibration(robot, SELFCALIBRATE_THESIS ? SelfCalibrationConfig::thesis() : SelfCalibrationConfig());
  selfCalibration.begin(micros(), calibration);  // measured in place; keeps a stored IR fit
  uint32_t lastPrint = micros();
  while (selfCalibration.update(micros()) == Status::Busy) {
    if (elapsedUs(micros(), lastPrint) >= 1000000UL) {
      lastPrint = micros();
      Serial.print(F("calibrating: "));
      Serial.print(toString(selfCalibration.step()));
      Serial.print(F(" "));
      Serial.print(int(100 * selfCalibration.fraction()));
      Serial.print(F("% "));
      Serial.print(selfCalibration.elapsedSeconds(micros()), 1);
      Serial.println(F(" s"));
    }
  }
  if (selfCalibration.status() != Status::Ok) {
    Serial.print(F("calibration failed: "));
    selfCalibration.printFailure(Serial);
    Serial.println(F(" (stored calibration unchanged)"));
    loadStored();
    return;
  }
  Serial.println(store.save(calibration) == Status::Ok ? F("calibration saved") : F("calibration NOT saved"));
}

void setup() {
  Serial.begin(115200);
  pinMode(kButtonPin, INPUT_PULLUP);
  const Status imu = robot.begin();
  if (imu != Status::Ok) {
    Serial.print(F("gyro: "));
    Serial.println(toString(imu));
    for (;;) {}
  }
  const Status loaded = loadStored();
  Serial.print(F("stored calibration: "));
  Serial.println(toString(loaded));
  // Calibrate if nothing is stored, if only an IR fit is (examples/IrSensorFit), or on request.
  if (loaded != Status::Ok || (calibration.stepsDone & kStepsAll) != kStepsAll || digitalRead(kButtonPin) == LOW)
    calibrate();
  robot.apply(calibration);
  robot.motion.begin(micros(), robot.yawDeg());  // headings from where the robot points now
  printCalibration(Serial, calibration);
  Serial.println(F("ready: s c l t v w x r"));
}

// One command line: a letter and an optional whole number.
void command(char c, int n, bool hasNumber) {
  switch (c) {
    case 's': robot.motion.square(hasNumber ? n : 30, speedCmS); break;
    case 'c': robot.motion.circle(hasNumber ? n : 30, speedCmS); break;
    case 'l': robot.motion.straight(hasNumber ? n : 100, speedCmS); break;
    case 't': robot.motion.turn(hasNumber ? n : 90); break;
    case 'v': if (hasNumber && n > 0) speedCmS = n; break;
    case 'w': wallBounce = true; break;
    case 'x': wallBounce = false; robot.motion.stop(); break;
    case 'r': robot.motion.stop(); calibrate(); robot.apply(calibration); robot.motion.begin(micros(), robot.yawDeg()); break;
    default: Serial.println(F("? s c l t v w x r")); return;
  }
  Serial.println(F("ok"));
}

char line[16];
uint8_t lineLength = 0;
Status lastMotion = Status::Ok;

void loop() {
  const Status motion = robot.update();
  if (motion != Status::Busy && lastMotion == Status::Busy) {
    Serial.print(F("done: "));
    Serial.print(toString(motion));
    Serial.print(F(", heading "));
    Serial.println(robot.yawDeg(), 1);
  }
  lastMotion = motion;
  if (wallBounce) {  // the thesis's wall-bounce search: straight until a wall, then turn away
    const bool wall = robot.ir.status() == Status::TooClose ||
                      (robot.ir.status() == Status::Ok && robot.ir.distanceCm() < 15);
    if (robot.motion.currentSegment() == SegmentKind::Drive && wall) {
      robot.motion.stop();
      turnSeed = turnSeed * 25173u + 13849u;  // a tiny generator: random() costs 300 B of flash
      robot.motion.turn(90 + turnSeed % 181);  // 90-270 deg, away from the wall
    } else if (robot.motion.isDone()) {
      robot.motion.drive(speedCmS, 0);
    }
  }
  while (Serial.available() > 0) {
    const char ch = char(Serial.read());
    if (ch != '\n' && ch != '\r') {
      if (lineLength < sizeof(line) - 1) line[lineLength++] = ch;
      continue;
    }
    line[lineLength] = 0;
    if (lineLength > 0) {
      int n = 0;
      bool hasNumber = false;
      for (uint8_t i = 1; i < lineLength; ++i) {
        if (line[i] >= '0' && line[i] <= '9') {
          n = 10 * n + (line[i] - '0');
          hasNumber = true;
        }
      }
      if (strchr(line, '-')) n = -n;
      command(line[0], n, hasNumber);
    }
    lineLength = 0;
  }
}
