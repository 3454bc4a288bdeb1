// Runtime test sketch written the plain Arduino way (Wire, Servo, EEPROM, Serial, millis): reads
// the MPU6050's WHO_AM_I with a repeated-start register read, counts boots in EEPROM byte 0,
// then sweeps a servo on pin 7 between 1300 and 1700 µs, one step per 20 ms frame, and prints
// the time once a second.
#include <EEPROM.h>
#include <Servo.h>
#include <Wire.h>

const uint8_t kMpuAddress = 0x68;
const uint8_t kWhoAmI = 0x75;
Servo wheel;
uint16_t pulse = 1300;
int16_t step = 10;
unsigned long lastFrameUs = 0;
unsigned long lastPrintMs = 0;

void setup() {
  Serial.begin(115200);
  Wire.begin();
  Wire.setClock(400000);
  Wire.beginTransmission(kMpuAddress);
  Wire.write(kWhoAmI);
  uint8_t err = Wire.endTransmission(false);
  uint8_t n = Wire.requestFrom(kMpuAddress, (uint8_t)1);
  Serial.print(F("WHO_AM_I err="));
  Serial.print(err);
  Serial.print(F(" n="));
  Serial.print(n);
  Serial.print(F(" value=0x"));
  Serial.println(n ? Wire.read() : 0, HEX);
  uint8_t boots = EEPROM.read(0);
  if (boots == 0xFF) boots = 0;
  EEPROM.update(0, boots + 1);
  Serial.print(F("boot "));
  Serial.println(boots + 1);
  wheel.attach(7);
  wheel.writeMicroseconds(pulse);
  lastFrameUs = micros();
}

void loop() {
  unsigned long now = micros();
  if (now - lastFrameUs >= 20000UL) {
    lastFrameUs += 20000UL;
    if (pulse >= 1700 || pulse <= 1290) step = -step;
    pulse += step;
    wheel.writeMicroseconds(pulse);
  }
  if (millis() - lastPrintMs >= 1000) {
    lastPrintMs += 1000;
    Serial.print(F("t="));
    Serial.println(lastPrintMs);
  }
}
