// The hardware seams: the few operations the library needs from a board, as template "concepts".
// Components are templated on them; src/encoderless/arduino/ holds the Arduino implementations,
// test/fakes/ the hand-written fakes, extras/sim/ the physical models. Nothing here has code: a
// type models a seam if it has these members (checked by the compiler where it is used).
//
// I2C bus (I2cBus)
//   Status read(uint8_t addr7, uint8_t reg, uint8_t* buf, uint8_t len);
//   Status write(uint8_t addr7, uint8_t reg, const uint8_t* buf, uint8_t len);
//     One register-addressed transfer; len may exceed the platform buffer (the adapter splits it,
//     re-sending the same register each chunk, which is right for streaming ports such as
//     FIFO_R_W / MEM_R_W; a block of auto-incrementing registers longer than the buffer (32 bytes
//     on AVR, 31 for writes) must be split by the caller, reg + offset per piece). Returns Ok,
//     BusNack, BusTimeout or BusError. Must never block longer than the adapter's timeout.
//
// Servo output (ServoOutput)
//   void writeMicroseconds(uint16_t pulseUs);   // start or keep pulsing at this width
//   void stop();                                // no pulses at all (a CR servo then stands still)
//   bool active() const;                        // pulses are being sent
//
// Analog input (AnalogInput)
//   uint16_t readRaw();                          // one ADC conversion, 0..maxRaw()
//   uint16_t maxRaw() const;                     // 1023 on AVR
//   float referenceVolts() const;                // 5.0 by default
//   (volts = raw * referenceVolts() / (maxRaw() + 1) is computed by the user of the seam)
//
// Storage (Storage)
//   uint16_t size() const;                       // bytes available
//   uint8_t read(uint16_t addr) const;
//   bool write(uint16_t addr, uint8_t value);    // false if the write did not happen
//
// Clock (Clock)
//   uint32_t micros();                           // only blocking wrappers and sketches use it
#ifndef ENCODERLESS_CORE_SEAMS_H
#define ENCODERLESS_CORE_SEAMS_H
#include "status.h"
#endif  // ENCODERLESS_CORE_SEAMS_H
