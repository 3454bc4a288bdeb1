// HarnessProbe: checks the firmware-in-the-loop harness itself (not the library). It talks to the
// MPU6050 address over Wire at 400 kHz (wake write, WHO_AM_I with a repeated start, read-back, a
// NACK from an empty address), takes analog readings, reads a button, counts boots in EEPROM and
// drives the two wheel servos with fixed pulses, printing what it sees. The harness checks the
// printed values against what its board answered and what it measured on the pins. Before the
// servos start, five bit-banged pulses of exactly kExactUs (interrupts off, cycle-counted delay)
// check the harness's own pulse measurement.
#include <EEPROM.h>
#include <Servo.h>
#include <Wire.h>

const uint8_t kMpu = 0x68;
const uint8_t kLeftPin = 7, kRightPin = 6, kButtonPin = 2;
const uint16_t kLeftUs = 1300, kRightUs = 1700;
const uint16_t kExactUs = 1234;

Servo left, right;

uint8_t readRegister(uint8_t reg, uint8_t* err) {
  Wire.beginTransmission(kMpu);
  Wire.write(reg);
  *err = Wire.endTransmission(false);  // repeated start
  if (Wire.requestFrom(kMpu, (uint8_t)1) != 1) return 0xFF;
  return Wire.read();
}

void printHex(const char* name, uint8_t v) {
  Serial.print(name);
  Serial.print(F("=0x"));
  if (v < 16) Serial.print('0');
  Serial.println(v, HEX);
}

void exactPulses() {
  volatile uint8_t* out = portOutputRegister(digitalPinToPort(kLeftPin));
  const uint8_t mask = digitalPinToBitMask(kLeftPin);
  pinMode(kLeftPin, OUTPUT);
  for (uint8_t i = 0; i < 5; ++i) {
    noInterrupts();
    *out |= mask;
    __builtin_avr_delay_cycles(kExactUs * (F_CPU / 1000000UL));
    *out &= uint8_t(~mask);
    interrupts();
    delay(20);
  }
}

void setup() {
  Serial.begin(115200);
  Serial.println(F("probe boot"));
  pinMode(kButtonPin, INPUT_PULLUP);
  Serial.print(F("button="));
  Serial.println(digitalRead(kButtonPin));

  Wire.begin();
  Wire.setClock(400000);
  Wire.beginTransmission(kMpu);
  Wire.write(0x6B);  // PWR_MGMT_1: wake up
  Wire.write(0x00);
  Serial.print(F("wake_err="));
  Serial.println(Wire.endTransmission());
  uint8_t err = 0;
  printHex("whoami", readRegister(0x75, &err));
  printHex("pwr", readRegister(0x6B, &err));
  Wire.beginTransmission(0x50);  // nobody there
  Serial.print(F("empty_err="));
  Serial.println(Wire.endTransmission());

  Serial.print(F("adc="));
  for (uint8_t i = 0; i < 8; ++i) {
    Serial.print(analogRead(A0));
    Serial.print(i < 7 ? ',' : '\n');
  }

  uint8_t boots = EEPROM.read(0);
  if (boots == 0xFF) boots = 0;
  EEPROM.update(0, boots + 1);
  Serial.print(F("boots="));
  Serial.println(boots + 1);

  exactPulses();
  left.attach(kLeftPin);
  right.attach(kRightPin);
  left.writeMicroseconds(kLeftUs);
  right.writeMicroseconds(kRightUs);
}

void loop() {
  static bool reported = false;
  if (!reported && millis() >= 600) {
    reported = true;
    Serial.print(F("button_later="));
    Serial.println(digitalRead(kButtonPin));
    Serial.print(F("adc_later="));
    Serial.println(analogRead(A0));
  }
  if (millis() >= 1000 && left.attached()) {
    left.detach();
    right.detach();
  }
  if (millis() >= 1100) {
    Serial.println(F("probe done"));
    for (;;) {
    }
  }
}
