// RelayTunes: SelfCalibration's yaw relay tune alone, twelve times in a row, on the calibration
// stored in EEPROM, printing Ku and Tu of each. It builds and runs unchanged natively
// (extras/sim/arduino/run_sketch) and in the firmware harness (extras/firmware/run), so the two
// loops can be compared on the same servo maps: a difference is then in the loop's timing, not in
// what B/C measured. Not an example: a measuring sketch. Needs a stored calibration (--eeprom FILE
// from a SelfCalibrate run).
#include <EEPROM.h>
#include <Servo.h>
#include <Wire.h>
#include <Encoderless.h>

using namespace encoderless;

ArduinoRobot<Servo> robot(7, 6, A0);
EepromStorage eeprom;
CalibrationStore<EepromStorage> store(eeprom);
CalibrationRecord calibration;

void idle(uint32_t us) {
  const uint32_t t0 = micros();
  while (micros() - t0 < us) robot.imu.update(micros());
}

void setup() {
  Serial.begin(115200);
  if (robot.begin() != Status::Ok || store.load(calibration) != Status::Ok) {
    Serial.println(F("relay: no gyro or no stored calibration"));
    for (;;) {}
  }
  robot.apply(calibration);
  idle(500000UL);
  for (uint8_t k = 0; k < 12; ++k) {
    RelayAutotunerConfig c;  // as SelfCalibration's step D
    c.relayRateDps = SelfCalibrationConfig::relayFraction * robot.motors.maxYawRateDps();
    c.hysteresisDeg = SelfCalibrationConfig::relayHysteresisDeg;
    RelayAutotuner relay(c);
    uint32_t tick = micros() - SelfCalibration<ArduinoRobot<Servo> >::kControlPeriodUs;
    robot.imu.update(micros());
    relay.begin(micros(), robot.yawDeg());
    while (!relay.isDone()) {
      const uint32_t now = micros();
      robot.imu.update(now);
      robot.ir.update(now);
      if (now - tick < SelfCalibration<ArduinoRobot<Servo> >::kControlPeriodUs) continue;
      tick = now;
      const float cmd = relay.update(now, robot.yawDeg());
      if (!relay.isDone()) robot.motors.drive(0.0f, cmd);
    }
    robot.motors.stop();
    const TuningResult r = relay.result();
    Serial.print(F("tune "));
    Serial.print(k);
    Serial.print(F(": "));
    Serial.print(toString(r.status));
    Serial.print(F(", Ku "));
    Serial.print(r.ultimateGain, 2);
    Serial.print(F(" 1/s, Tu "));
    Serial.print(r.ultimatePeriodS, 4);
    Serial.println(F(" s"));
    idle(1500000UL);
  }
  Serial.println(F("relay tunes done"));
}

void loop() {}
