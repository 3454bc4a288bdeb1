// Native Arduino runtime: the Arduino API a sketch uses, on a simulated board (sim::Board) and on
// SIMULATED time, so the unchanged example sketches compile with the host compiler and drive the
// virtual robot faster than real time. Modelled on the AVR core 1.8 (Arduino Mega numbering:
// A0 = 54, LED_BUILTIN = 13): the same names, macros (min, max, abs, constrain, round...) and
// print formats (floats are formatted in float, as on AVR where double is 32-bit).
// Not here: String, interrupts (attachInterrupt is a no-op), PWM (analogWrite is recorded only).
//
// Time: only the runtime's cost model advances it (arduino_sim.h lists the figures): micros() and
// millis() cost 4 µs per call, digital I/O 4 µs, analogRead 112 µs, each I2C byte 25 µs at 400 kHz,
// Serial output drains at the baud rate through a 64-byte buffer, an EEPROM byte write 3.4 ms,
// delay() what it says. The sketch's own computation is charged by the compute model (on unless
// EL_SIM_COMPUTE=0): figures measured on the AVR build, at the Arduino call that follows the work
// (driver work per Wire.requestFrom, a control step's before its first servo write...;
// arduino_sim.h has them and where they come from). A servo acts on a written width when that
// pulse has ended (EL_SIM_SERVO_PULSE=0: at once).
// Host-only, C++17.
#ifndef ARDUINO_SIM_ARDUINO_H
#define ARDUINO_SIM_ARDUINO_H

// The C and C++ headers the macros below would break are included first (include guards then
// make later inclusions harmless), as the AVR core does with its C headers.
#include <ctype.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "avr/pgmspace.h"

#ifndef ARDUINO
#define ARDUINO 10819
#endif
#define ARDUINO_SIM 1
#define ARDUINO_ARCH_SIM 1
#ifndef F_CPU
#define F_CPU 16000000L
#endif

// ---- types and constants (as the AVR core) ----
typedef bool boolean;
typedef uint8_t byte;
typedef unsigned int word;

#define HIGH 0x1
#define LOW 0x0
#define INPUT 0x0
#define OUTPUT 0x1
#define INPUT_PULLUP 0x2

#define CHANGE 1
#define FALLING 2
#define RISING 3

#define LSBFIRST 0
#define MSBFIRST 1

#define DEC 10
#define HEX 16
#define OCT 8
#define BIN 2

#define DEFAULT 1
#define EXTERNAL 0
#define INTERNAL1V1 2
#define INTERNAL2V56 3
#define INTERNAL INTERNAL1V1

#define PI 3.1415926535897932384626433832795
#define HALF_PI 1.5707963267948966192313216916398
#define TWO_PI 6.283185307179586476925286766559
#define DEG_TO_RAD 0.017453292519943295769236907684886
#define RAD_TO_DEG 57.295779513082320876798154814105
#define EULER 2.718281828459045235360287471352

#define SERIAL_8N1 0x06
#define SERIAL_8E1 0x26
#define SERIAL_8O1 0x36
#define SERIAL_8N2 0x0E

#define NUM_DIGITAL_PINS 70
#define NUM_ANALOG_INPUTS 16
#define LED_BUILTIN 13

static const uint8_t A0 = 54, A1 = 55, A2 = 56, A3 = 57, A4 = 58, A5 = 59, A6 = 60, A7 = 61;
static const uint8_t A8 = 62, A9 = 63, A10 = 64, A11 = 65, A12 = 66, A13 = 67, A14 = 68, A15 = 69;
static const uint8_t SDA = 20, SCL = 21;

#define clockCyclesPerMicrosecond() (F_CPU / 1000000L)
#define clockCyclesToMicroseconds(a) ((a) / clockCyclesPerMicrosecond())
#define microsecondsToClockCycles(a) ((a)*clockCyclesPerMicrosecond())
#define digitalPinToInterrupt(p) ((p) == 2 ? 0 : ((p) == 3 ? 1 : ((p) >= 18 && (p) <= 21 ? 23 - (p) : -1)))
#define NOT_AN_INTERRUPT -1

// ---- digital and analog I/O ----
void pinMode(uint8_t pin, uint8_t mode);
void digitalWrite(uint8_t pin, uint8_t val);
int digitalRead(uint8_t pin);
/// pin: A0..A15 or a channel number 0..15 (as the Mega core). 0..1023.
int analogRead(uint8_t pin);
void analogReference(uint8_t mode);
void analogWrite(uint8_t pin, int val);
unsigned long pulseIn(uint8_t pin, uint8_t state, unsigned long timeoutUs = 1000000L);
void tone(uint8_t pin, unsigned int frequency, unsigned long durationMs = 0);
void noTone(uint8_t pin);
void attachInterrupt(uint8_t interruptNum, void (*userFunc)(void), int mode);
void detachInterrupt(uint8_t interruptNum);
inline void interrupts() {}
inline void noInterrupts() {}
inline void yield() {}

// ---- time (simulated) ----
unsigned long millis();
unsigned long micros();
void delay(unsigned long ms);
void delayMicroseconds(unsigned int us);

// ---- random numbers (a deterministic generator; randomSeed() restarts it) ----
long random(long howbig);
long random(long howsmall, long howbig);
void randomSeed(unsigned long seed);
long map(long x, long in_min, long in_max, long out_min, long out_max);

// ---- bits and bytes ----
#define lowByte(w) ((uint8_t)((w)&0xff))
#define highByte(w) ((uint8_t)((w) >> 8))
#define bitRead(value, bit) (((value) >> (bit)) & 0x01)
#define bitSet(value, bit) ((value) |= (1UL << (bit)))
#define bitClear(value, bit) ((value) &= ~(1UL << (bit)))
#define bitToggle(value, bit) ((value) ^= (1UL << (bit)))
#define bitWrite(value, bit, bitvalue) ((bitvalue) ? bitSet(value, bit) : bitClear(value, bit))
#define bit(b) (1UL << (b))
inline unsigned int makeWord(unsigned int w) { return w; }
inline unsigned int makeWord(unsigned char h, unsigned char l) { return (unsigned(h) << 8) | l; }
#define word(...) makeWord(__VA_ARGS__)

// ---- flash strings ----
class __FlashStringHelper;
#define F(string_literal) (reinterpret_cast<const __FlashStringHelper*>(PSTR(string_literal)))

// ---- Print / Stream / Serial (String-free) ----
class Print;
class Printable {
 public:
  virtual ~Printable() {}
  virtual size_t printTo(Print& p) const = 0;
};

class Print {
 public:
  virtual ~Print() {}
  virtual size_t write(uint8_t c) = 0;
  virtual size_t write(const uint8_t* buffer, size_t size);
  size_t write(const char* str) { return str ? write(reinterpret_cast<const uint8_t*>(str), strlen(str)) : 0; }
  size_t write(const char* buffer, size_t size) { return write(reinterpret_cast<const uint8_t*>(buffer), size); }
  virtual int availableForWrite() { return 0; }
  virtual void flush() {}
  int getWriteError() { return writeError_; }
  void clearWriteError() { writeError_ = 0; }

  size_t print(const __FlashStringHelper* s);
  size_t print(const char s[]);
  size_t print(char c);
  size_t print(unsigned char n, int base = DEC);
  size_t print(int n, int base = DEC);
  size_t print(unsigned int n, int base = DEC);
  size_t print(long n, int base = DEC);
  size_t print(unsigned long n, int base = DEC);
  size_t print(double n, int digits = 2);
  size_t print(const Printable& p);

  size_t println(const __FlashStringHelper* s);
  size_t println(const char s[]);
  size_t println(char c);
  size_t println(unsigned char n, int base = DEC);
  size_t println(int n, int base = DEC);
  size_t println(unsigned int n, int base = DEC);
  size_t println(long n, int base = DEC);
  size_t println(unsigned long n, int base = DEC);
  size_t println(double n, int digits = 2);
  size_t println(const Printable& p);
  size_t println();

 protected:
  void setWriteError(int err = 1) { writeError_ = err; }

 private:
  size_t printNumber(unsigned long long n, uint8_t base);
  size_t printFloat(double number, uint8_t digits);
  int writeError_ = 0;
};

class Stream : public Print {
 public:
  virtual int available() = 0;
  virtual int read() = 0;
  virtual int peek() = 0;
  /// Milliseconds (simulated) that readBytes()/parseInt() wait for a byte; 1000 by default.
  void setTimeout(unsigned long timeoutMs) { timeoutMs_ = timeoutMs; }
  unsigned long getTimeout() { return timeoutMs_; }
  size_t readBytes(char* buffer, size_t length);
  size_t readBytes(uint8_t* buffer, size_t length) { return readBytes(reinterpret_cast<char*>(buffer), length); }
  size_t readBytesUntil(char terminator, char* buffer, size_t length);
  /// The next integer in the stream (skips other characters; 0 after a timeout).
  long parseInt();

 protected:
  int timedRead();
  int timedPeek();
  unsigned long timeoutMs_ = 1000;
};

/// UART0 over sim::Board::serialWrite/serialRead. Output takes simulated time at the baud rate
/// through a 64-byte buffer (write() blocks only when the buffer is full); input is whatever the
/// board offers (a 64-byte receive buffer).
class HardwareSerial : public Stream {
 public:
  void begin(unsigned long baud) { begin(baud, SERIAL_8N1); }
  void begin(unsigned long baud, uint8_t config);
  void end();
  int available() override;
  int peek() override;
  int read() override;
  int availableForWrite() override;
  void flush() override;
  size_t write(uint8_t c) override;
  size_t write(const uint8_t* buffer, size_t size) override;
  using Print::write;
  explicit operator bool() { return true; }
  /// Internal: forget buffers and baud rate (the runtime calls it when a run starts).
  void resetForRun();

 private:
  void pull();
  unsigned long baud_ = 0;
  uint64_t txEndNs_ = 0;  // when the UART will have sent everything queued (simulated ns)
  uint8_t rx_[64] = {};
  uint8_t rxHead_ = 0, rxCount_ = 0;
};

extern HardwareSerial Serial;

// ---- math helpers as AVR core macros (defined last, after the headers they would break) ----
#ifdef abs
#undef abs
#endif
#define min(a, b) ((a) < (b) ? (a) : (b))
#define max(a, b) ((a) > (b) ? (a) : (b))
#define abs(x) ((x) > 0 ? (x) : -(x))
#define constrain(amt, low, high) ((amt) < (low) ? (low) : ((amt) > (high) ? (high) : (amt)))
#define round(x) ((x) >= 0 ? (long)((x) + 0.5) : (long)((x)-0.5))
#define radians(deg) ((deg)*DEG_TO_RAD)
#define degrees(rad) ((rad)*RAD_TO_DEG)
#define sq(x) ((x) * (x))

// The sketch's entry points.
void setup();
void loop();

#endif  // ARDUINO_SIM_ARDUINO_H
