// All Arduino adapters of the hardware seams: WireBus, ServoPin<ServoT>, AnalogPin,
// EepromStorage, ArduinoClock. The Arduino bindings exist only when ARDUINO is defined (the
// templates WireBusT, EepromStorageT and ServoPin are always there, for tests on the host).
#ifndef ENCODERLESS_ARDUINO_ARDUINO_H
#define ENCODERLESS_ARDUINO_ARDUINO_H

#include "analog_pin.h"
#include "arduino_clock.h"
#include "eeprom_storage.h"
#include "servo_pin.h"
#include "wire_bus.h"

#endif  // ENCODERLESS_ARDUINO_ARDUINO_H
