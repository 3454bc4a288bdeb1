// Runtime test sketch that reaches the hardware only through the library's Arduino adapters:
// encoderless::WireBus (chunked reads, the Wire timeout), ServoPin<Servo>, AnalogPin and
// EepromStorage. It reads WHO_AM_I and a 64-byte burst from a streaming register, prints the
// IR voltage on A0, writes a byte to EEPROM, starts a servo and stops it after a second.
#include <Encoderless.h>
#include <Servo.h>

encoderless::WireBus bus;
encoderless::ServoPin<Servo> wheel(6);
encoderless::AnalogPin ir(A0);
encoderless::EepromStorage storage;
encoderless::ArduinoClock timer;
uint32_t startUs = 0;
bool stopped = false;

void setup() {
  Serial.begin(115200);
  bus.begin();
  uint8_t who = 0;
  encoderless::Status s = bus.read(0x68, 0x75, &who, 1);
  Serial.print(F("who "));
  Serial.print(encoderless::toString(s));
  Serial.print(' ');
  Serial.println(who, HEX);
  uint8_t burst[64];
  s = bus.read(0x68, 0x74, burst, sizeof burst);
  Serial.print(F("burst "));
  Serial.print(encoderless::toString(s));
  Serial.print(' ');
  Serial.print(burst[0]);
  Serial.print(' ');
  Serial.println(burst[63]);
  Serial.print(F("ir "));
  Serial.println(ir.readVolts(), 3);
  Serial.print(F("eeprom "));
  Serial.println(storage.write(100, 0x5A) ? F("ok") : F("failed"));
  wheel.writeMicroseconds(1600);
  startUs = timer.micros();
}

void loop() {
  if (!stopped && encoderless::elapsedUs(timer.micros(), startUs) >= 1000000UL) {
    wheel.stop();
    stopped = true;
    Serial.println(F("stopped"));
  }
}
