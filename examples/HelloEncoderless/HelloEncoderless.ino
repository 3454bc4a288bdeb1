// HelloEncoderless: the smallest sketch that uses the library. It prints the library version over
// Serial once a second, which shows that the library is installed and the board runs it.
// Open the Serial Monitor at 115200 baud.
#include <Encoderless.h>

void setup() {
  Serial.begin(115200);
}

void loop() {
  Serial.print(F("Encoderless "));
  Serial.println(encoderless::versionString());
  delay(1000);
}
