// MotorResponse: the thesis's response-curve experiment. One servo is swept from 1000 to 2000 us
// while the other stands still, so the robot pivots on the stopped wheel and the gyro's yaw rate
// is that motor's contribution omega. Prints CSV (the columns of extras/data/gnbot/motor_sweep_*.csv)
// and then the servo map fitted to each sweep. Serial Monitor at 115200 baud; give the robot room
// to spin. Pins as on the GNBot: left servo D7, right servo D6.
#include <Servo.h>
#include <Encoderless.h>

using namespace encoderless;

WireBus bus;
Mpu6050<WireBus> imu(bus);
ServoPin<Servo> leftServo(7), rightServo(6);

const uint16_t kFirstUs = 1000, kLastUs = 2000, kStepUs = 10;
const uint8_t kPoints = (kLastUs - kFirstUs) / kStepUs + 1;
uint16_t pulseUs[kPoints];
float rateRadS[kPoints];

// Keep the gyro integrating for a while (the only waiting this sketch does).
void runFor(uint32_t us) {
  const uint32_t start = micros();
  while (micros() - start < us) imu.update(micros());
}

void sweep(ServoPin<Servo>& servo, const __FlashStringHelper* name) {
  for (uint8_t i = 0; i < kPoints; ++i) {
    pulseUs[i] = kFirstUs + i * kStepUs;
    servo.writeMicroseconds(pulseUs[i]);
    runFor(200000);  // let the servo reach its speed
    const float startDeg = imu.yawDeg();
    runFor(300000);
    rateRadS[i] = degToRad(angleDiffDeg(imu.yawDeg(), startDeg)) / 0.3f;
    Serial.print(name);
    Serial.print(',');
    Serial.print(pulseUs[i]);
    Serial.print(',');
    Serial.println(rateRadS[i], 4);
  }
  servo.stop();
  runFor(500000);
}

void printFit(const __FlashStringHelper* name) {
  const SweepFitResult fit = fitSweep(pulseUs, rateRadS, kPoints);
  Serial.print(F("# "));
  Serial.print(name);
  Serial.print(F(": "));
  if (fit.status != Status::Ok) {
    Serial.println(toString(fit.status));
    return;
  }
  Serial.print(F("dead band "));
  Serial.print(fit.deadBandLowUs);
  Serial.print('-');
  Serial.print(fit.deadBandHighUs);
  Serial.print(F(" us, linear to "));
  Serial.print(fit.map.maxPositiveRadS());
  Serial.print(F(" rad/s at "));
  Serial.print(fit.map.positive().topPulseUs, 0);
  Serial.print(F(" us and "));
  Serial.print(fit.map.maxNegativeRadS());
  Serial.print(F(" rad/s at "));
  Serial.print(fit.map.negative().topPulseUs, 0);
  Serial.println(F(" us"));
}

void setup() {
  Serial.begin(115200);
  bus.begin();
  const Status s = imu.begin(micros());
  if (s != Status::Ok) {
    Serial.print(F("gyro: "));
    Serial.println(toString(s));
    return;
  }
  Serial.println(F("# keep the robot still: measuring the gyro bias"));
  imu.calibrateAtRest(micros());
  while (imu.isCalibrating()) imu.update(micros());
  Serial.println(F("motor,pulse_us,yaw_rate_rad_s"));
  sweep(leftServo, F("left"));
  printFit(F("left"));
  sweep(rightServo, F("right"));
  printFit(F("right"));
}

void loop() {}
