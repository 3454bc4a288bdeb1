// YawStepResponse: the thesis's yaw-controller test. The heading PID follows a target that steps
// by 90 deg every 4 s for 16 s, then a +-45 deg sinusoid of period 4 s for 16 s, over and over.
// Target, heading and the commanded yaw rate are printed as label:value lines for the Serial
// Plotter (115200 baud). Uses the calibration SelfCalibrate stored in EEPROM, or the thesis's
// values if there is none. Pins as on the GNBot: left servo D7, right servo D6.
#include <EEPROM.h>
#include <Servo.h>
#include <Encoderless.h>

using namespace encoderless;

WireBus bus;
Mpu6050<WireBus> imu(bus);
ServoPin<Servo> leftServo(7), rightServo(6);
Mixer<ServoPin<Servo>, ServoPin<Servo> > motors(leftServo, rightServo);
EepromStorage eeprom;
CalibrationStore<EepromStorage> store(eeprom);
Pid pid;

const uint32_t kLoopUs = 10000;  // 100 Hz control
uint32_t startUs, lastUs;
float startDeg;
bool saturated = false;

// Target heading relative to the start, deg: 0/90 steps, then a sinusoid.
float targetAt(float t) {
  const float phase = fmodf(t, 32.0f);
  if (phase < 16.0f) return (int(phase / 4.0f) & 1) ? 90.0f : 0.0f;
  return 45.0f * sinf(kTwoPi * phase / 4.0f);
}

void setup() {
  Serial.begin(115200);
  CalibrationRecord calib;
  if (store.load(calib) != Status::Ok) calib.setDefaults();
  bus.begin();
  if (imu.begin(micros()) != Status::Ok) {
    Serial.println(F("no gyro"));
    while (true) {}
  }
  motors.setMaps(servoMapFromCalibration(calib.servo[kLeftMotor][kForward], calib.servo[kLeftMotor][kBackward]),
                 servoMapFromCalibration(calib.servo[kRightMotor][kForward], calib.servo[kRightMotor][kBackward]));
  pid.setGains(PidGains{calib.pidKp, calib.pidKi, calib.pidKd});
  pid.setOutputLimit(motors.maxYawRateDps());
  imu.calibrateAtRest(micros());
  while (imu.isCalibrating()) imu.update(micros());
  startUs = lastUs = micros();
  startDeg = imu.yawDeg();
}

void loop() {
  const uint32_t now = micros();
  imu.update(now);
  if (now - lastUs < kLoopUs) return;
  const float dtS = (now - lastUs) * 1e-6f;
  lastUs = now;
  const float target = startDeg + targetAt((now - startUs) * 1e-6f);
  const float rateDps = pid.updateHeading(target, imu.yawDeg(), dtS, saturated);
  saturated = motors.drive(0.0f, rateDps).yawSaturated;
  Serial.print(F("target:"));
  Serial.print(target - startDeg);
  Serial.print(F(",heading:"));
  Serial.print(imu.yawDeg() - startDeg);
  Serial.print(F(",rate_dps:"));
  Serial.println(rateDps);
}
