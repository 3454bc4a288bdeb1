// The GNBot's original controller, for comparison in the simulator only: wall-bounce search with
// open-loop speed settings and no gyro, as the robots ran before the thesis. Both servos get the
// same nominal speed through Servo.write(90 +- v) (mirrored), so any difference between the two
// servos bends every "straight" leg into an arc; at a wall it spins for a random time.
#include <Servo.h>

const uint8_t kLeftServoPin = 7, kRightServoPin = 6, kIrPin = A0;
const int kSpeed = 12;          // Servo.write() units away from 90, as the original firmware used
const int kWallAdc = 270;       // about 15 cm on a GP2Y0A21
Servo left, right;
uint32_t turnUntilMs = 0;

void drive(int l, int r) {
  left.write(90 - l);   // the left servo is mirrored
  right.write(90 + r);
}

void setup() {
  Serial.begin(115200);
  left.attach(kLeftServoPin);
  right.attach(kRightServoPin);
  randomSeed(analogRead(A1));
  Serial.println(F("open-loop wall bounce"));
}

void loop() {
  const uint32_t now = millis();
  if (now < turnUntilMs) return;
  if (analogRead(kIrPin) > kWallAdc) {
    drive(-kSpeed, kSpeed);  // spin in place, time-based: no sensor says how far
    turnUntilMs = now + uint32_t(random(600, 1800));
    return;
  }
  drive(kSpeed, kSpeed);
}
