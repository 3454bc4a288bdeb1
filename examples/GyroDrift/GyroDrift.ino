// GyroDrift: the thesis's static gyro-drift experiment ("Minimization of gyroscope drift"). Leave
// the robot still from power-up. The sketch starts the MPU6050 in raw-gyro mode, measures the bias
// at rest (calibrateAtRest, about 8 s) and keeps refreshing it while the robot stays still
// (zero-velocity update). Once a second it prints the yaw (degrees, CCW positive) and the drift
// rate over the last 10 s (degrees per minute) as `yaw:<deg> drift:<deg/min>`, the format the
// Arduino Serial Plotter draws. Before the calibration ends the drift is the raw bias; afterwards it
// should stay well inside +-0.5 deg/min (the thesis waited 23 s for the DMP to get there).
// Serial at 115200 baud; MPU6050 on the I2C pins (SDA/SCL), address 0x68 (AD0 low).
#include <Encoderless.h>

using namespace encoderless;

WireBus bus;
Mpu6050<WireBus> imu(bus);

const uint32_t kPrintUs = 1000000;  // one line per second
const uint8_t kWindowS = 10;        // drift measured over the last 10 lines
float history[kWindowS];            // yaw of the last kWindowS lines, oldest first
uint8_t filled = 0;
bool started = false;
bool reported = false;
uint32_t lastUs = 0;

void setup() {
  Serial.begin(115200);
  bus.begin();
}

void loop() {
  const uint32_t now = micros();
  if (!started) {
    // Retry once a second until the chip answers (it may still be powering up, or be unplugged).
    if (now - lastUs < kPrintUs && lastUs != 0) return;
    lastUs = now;
    const Status s = imu.begin(now);
    if (s != Status::Ok) {
      Serial.print(F("# MPU6050: "));
      Serial.println(toString(s));
      return;
    }
    imu.calibrateAtRest(now);
    imu.setStationary(true);  // nothing moves the robot in this experiment
    started = true;
    return;
  }
  imu.update(now);
  if (!reported && !imu.isCalibrating()) {
    reported = true;
    Serial.print(F("# calibration: "));
    Serial.print(toString(imu.calibrationStatus()));
    Serial.print(F(", bias "));
    Serial.print(imu.biasDps(), 4);
    Serial.print(F(" deg/s, residual "));
    Serial.print(imu.residualDriftDpm(), 3);
    Serial.println(F(" deg/min"));
  }
  if (now - lastUs < kPrintUs) return;
  lastUs += kPrintUs;
  const float yaw = imu.yawDeg();
  float drift = 0.0f;
  if (filled > 0) drift = (yaw - history[0]) / float(filled) * 60.0f;
  if (filled == kWindowS) {
    for (uint8_t i = 1; i < kWindowS; ++i) history[i - 1] = history[i];
    --filled;
  }
  history[filled++] = yaw;
  Serial.print(F("yaw:"));
  Serial.print(yaw, 3);
  Serial.print(F(" drift:"));
  Serial.println(drift, 3);
}
