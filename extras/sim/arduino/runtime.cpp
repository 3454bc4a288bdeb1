// The native Arduino runtime's implementation: the Arduino API of Arduino.h, Wire.h, Servo.h and
// EEPROM.h over a sim::Board, the cost model and the sketch runner (arduino_sim.h).
// arduino_sim.h (and the standard headers) first: Arduino.h's AVR-style macros (min, max, abs,
// round...) must not meet standard headers parsed after it. Nothing below uses those names, so
// this file can also be included as a whole into a test (a unity build) with the macros defined.
#include "arduino_sim.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <atomic>
#include <stdexcept>
#include <string>

#include "EEPROM.h"
#include "Servo.h"
#include "Wire.h"

HardwareSerial Serial;
TwoWire Wire;
EEPROMClass EEPROM;

namespace arduino_sim {

bool Costs::switchFromEnvironment(const char* name) {
  const char* v = getenv(name);
  if (!v || !*v) return true;
  return !(strcmp(v, "0") == 0 || strcasecmp(v, "off") == 0 || strcasecmp(v, "false") == 0 ||
           strcasecmp(v, "no") == 0);
}

namespace {

struct State {
  sim::Board* board = nullptr;
  Costs costs;
  uint32_t microsOffset = 0;
  uint64_t owedNs = 0;  // fractions of a µs not yet spent
  // run control
  bool running = false;
  uint64_t deadlineUs = 0;
  bool stop = false;
  std::string stopReason;
  std::function<bool()> stopWhen;
  std::string untilOutput;
  std::string output;
  // pins
  uint8_t mode[NUM_DIGITAL_PINS] = {};
  uint8_t level[NUM_DIGITAL_PINS] = {};
  uint8_t analogRef = DEFAULT;
  // random: the Park-Miller "minimal standard" generator (what avr-libc's random() is)
  uint32_t rng = 1;
  // The Servo library's pulse train (Costs::servoPulse): one timer pulses the channels one after
  // the other in frames of kServoFrameUs, channel k rising where channel k-1 falls; a channel's
  // pulse has the width the channel had at its rise and reaches the board at its fall.
  struct ServoChannel {
    uint8_t pin = 0;
    bool inRun = false;     // attached at least once since begin(): it has its slot in the frame
    bool attached = false;
    bool driving = false;   // its pulse now rising was started while attached (a detach cuts it)
    uint16_t us = 1500;     // its width now (what its next rise takes)
    bool rose = false;
    uint64_t lastRiseUs = 0;
    bool stopDue = false;   // detached: the servo stops once its next pulse is missing
    uint64_t stopAtUs = 0;
  };
  ServoChannel servo[MAX_SERVOS];
  bool trainRunning = false;
  uint64_t trainNextUs = 0;    // the next edge: the current pulse's fall, or the next frame's start
  uint64_t frameStartUs = 0;
  int trainChannel = -1;       // the channel whose pulse ends at trainNextUs; -1: the idle gap
  uint8_t stopsDue = 0;        // channels with stopDue set
  // The attach that started the train (progressCount() right after it, its channel) while its
  // first frame is still to come: ServoPin writes right after an attach, and on the AVR the
  // computation the compute model charges at that write came before the attach.
  uint64_t trainStartProgress = ~uint64_t(0);
  int trainStartChannel = -1;
  uint16_t trainWidthUs = 0;   // that pulse's width
  // the compute model's servo steps
  uint64_t servoProgress = ~uint64_t(0);  // progressCount() after the last servo write
  uint64_t servoStepUs = 0;               // when the last step's first write came
  bool servoStepSeen = false;
};

// Namespace scope, not a function-local static: st() is on every simulated-time path and a
// local static costs a guard check per call. Only the thread running the sketch writes it.
State gState;
inline State& st() { return gState; }

// Written by the sketch's thread only (a plain load and store, no locked increment), read by
// the runner's watchdog thread.
std::atomic<uint64_t> gProgress{0};

void checkStop() {
  State& s = st();
  if (!s.running) return;
  if (!s.stop && s.stopWhen && s.stopWhen()) {
    s.stop = true;
    s.stopReason = "stop condition";
  }
  if (s.stop) throw StopSketch{s.stopReason};
}

void spendNs(uint64_t ns) {
  State& s = st();
  s.owedNs += ns;
  const uint64_t us = s.owedNs / 1000;
  s.owedNs %= 1000;
  spend(us);
}

// The pulse train's constants, the AVR Servo library's (extras/libraries/Servo): the first frame
// starts 50 µs after the timer (its shortest time ahead), frames are REFRESH_INTERVAL apart unless
// the pulses fill them (then 50 µs after the last fall). A detached servo stops when its next
// pulse is missing: 1.1 frames after its last rise, as the firmware harness decides.
const uint64_t kServoFrameUs = 20000, kServoAheadUs = 50, kServoMissingUs = 22000;

// The next attached-this-run channel after `from` (-1 = from the start), or -1.
int nextServoChannel(int from) {
  State& s = st();
  for (int c = from + 1; c < MAX_SERVOS; ++c)
    if (s.servo[c].inRun) return c;
  return -1;
}

// Works off the pulse train's edges and the detached servos' stops up to upToUs, each at its own
// time (the board advanced to it first).
void runServos(uint64_t upToUs) {
  State& s = st();
  for (;;) {
    uint64_t at = s.trainRunning ? s.trainNextUs : ~uint64_t(0);
    int stopCh = -1;
    if (s.stopsDue)
      for (int c = 0; c < MAX_SERVOS; ++c)
        if (s.servo[c].stopDue && s.servo[c].stopAtUs < at) at = s.servo[c].stopAtUs, stopCh = c;
    if (at > upToUs) return;
    if (at > s.board->nowUs()) s.board->advanceTo(at);
    if (stopCh >= 0) {
      s.servo[stopCh].stopDue = false;
      --s.stopsDue;
      s.board->servoStop(s.servo[stopCh].pin);
      continue;
    }
    int next;
    if (s.trainChannel >= 0) {  // the current pulse falls
      State::ServoChannel& ch = s.servo[s.trainChannel];
      if (ch.driving) s.board->servoPulse(ch.pin, s.trainWidthUs);
      ch.driving = false;
      next = nextServoChannel(s.trainChannel);
    } else {  // a frame starts
      s.frameStartUs = at;
      next = nextServoChannel(-1);
    }
    if (next >= 0) {
      State::ServoChannel& ch = s.servo[next];
      ch.driving = ch.attached;
      ch.rose = true;
      ch.lastRiseUs = at;
      s.trainChannel = next;
      s.trainWidthUs = ch.us;
      s.trainNextUs = at + ch.us;
    } else {
      s.trainChannel = -1;
      const uint64_t used = at - s.frameStartUs;
      s.trainNextUs = s.frameStartUs + (used + kServoAheadUs < kServoFrameUs ? kServoFrameUs : used + kServoAheadUs);
    }
  }
}

uint32_t nextRandom() {
  State& s = st();
  s.rng = uint32_t((uint64_t(s.rng) * 16807u) % 2147483647u);
  return s.rng;
}

}  // namespace

void begin(sim::Board& board) {
  State& s = st();
  s.board = &board;
  s.owedNs = 0;
  s.stop = false;
  s.stopReason.clear();
  s.output.clear();
  for (int i = 0; i < NUM_DIGITAL_PINS; ++i) {
    s.mode[i] = INPUT;
    s.level[i] = LOW;
  }
  s.analogRef = DEFAULT;
  s.rng = 1;
  for (State::ServoChannel& c : s.servo) c = State::ServoChannel();
  s.trainRunning = false;
  s.trainChannel = -1;
  s.stopsDue = 0;
  s.trainStartProgress = ~uint64_t(0);
  s.trainStartChannel = -1;
  s.servoProgress = ~uint64_t(0);
  s.servoStepSeen = false;
  Serial.resetForRun();
  Wire.resetForRun();
}

void end() {
  State& s = st();
  s.board = nullptr;
  s.running = false;
}

bool attached() { return st().board != nullptr; }

sim::Board& board() {
  sim::Board* b = st().board;
  if (!b) throw std::logic_error("arduino_sim: no board attached (call arduino_sim::begin or run)");
  return *b;
}

Costs& costs() { return st().costs; }

uint64_t progressCount() { return gProgress.load(std::memory_order_relaxed); }

void spend(uint64_t us) {
  gProgress.store(gProgress.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  State& s = st();
  sim::Board& b = board();
  uint64_t target = b.nowUs() + us;
  if (s.running && s.deadlineUs && target >= s.deadlineUs) {
    runServos(s.deadlineUs);
    if (s.deadlineUs > b.nowUs()) b.advanceTo(s.deadlineUs);
    s.stop = true;
    s.stopReason = "time limit";
    throw StopSketch{s.stopReason};
  }
  runServos(target);
  if (target > b.nowUs()) b.advanceTo(target);
  checkStop();
}

// The Servo library's first frame after its timer starts now (plus the board's phase).
static uint64_t firstFrameUs() {
  State& s = st();
  return s.board->nowUs() + kServoAheadUs + s.board->servoFramePhaseUs() % kServoFrameUs;
}

// A servo attached (or re-attached) with this width: without the pulse model the board has it
// at once; with it the channel takes its slot in the pulse train, and the train starts (the
// library's timer starts at an attach while no channel is attached).
static void attachServo(uint8_t channel, uint8_t pin, uint16_t us) {
  State& s = st();
  if (!s.costs.servoPulse) {
    s.board->servoWrite(pin, us);
    return;
  }
  runServos(s.board->nowUs());
  State::ServoChannel& ch = s.servo[channel];
  bool any = false;
  for (const State::ServoChannel& c : s.servo) any = any || c.attached;
  if (ch.stopDue) {
    if (ch.pin != pin) s.board->servoStop(ch.pin);  // moved to another pin
    ch.stopDue = false;
    --s.stopsDue;
  }
  ch.pin = pin;
  ch.us = us;
  ch.inRun = ch.attached = true;
  if (!any) {
    s.trainRunning = true;
    s.trainChannel = -1;
    s.trainNextUs = firstFrameUs();
    s.trainStartProgress = progressCount();
    s.trainStartChannel = channel;
  }
}

// A write right after the attach that started the train (nothing between them): its computation
// is charged at the write, but on the AVR it came before the attach, so the train's first frame
// waits for it (else it would rise with the width from before the write). Returns true if so; the
// write then calls servoTrainRestarted() once its computation is charged.
static bool holdTrainStart(uint8_t channel) {
  State& s = st();
  if (!s.costs.servoPulse || !s.trainRunning || s.trainStartChannel != channel ||
      s.trainStartProgress != progressCount())
    return false;
  s.trainNextUs = ~uint64_t(0);
  return true;
}

static void servoTrainRestarted() {
  State& s = st();
  s.trainNextUs = firstFrameUs();
  s.trainStartProgress = ~uint64_t(0);
}

// A new width: without the pulse model the board has it at once; with it the channel's next rise
// takes it.
static void sendServo(uint8_t channel, uint8_t pin, uint16_t us) {
  State& s = st();
  if (!s.costs.servoPulse) {
    s.board->servoWrite(pin, us);
    return;
  }
  runServos(s.board->nowUs());
  s.servo[channel].us = us;
}

// A detach: without the pulse model the servo stops at once; with it a pulse now rising is cut
// (the servo never sees it) and the servo stops when its next pulse is missing. The channel keeps
// its slot (the library's timer still counts its width); with no channel attached the timer stops.
static void detachServo(uint8_t channel, uint8_t pin) {
  State& s = st();
  if (!s.costs.servoPulse) {
    s.board->servoStop(pin);
    return;
  }
  runServos(s.board->nowUs());
  State::ServoChannel& ch = s.servo[channel];
  ch.attached = ch.driving = false;
  if (!ch.stopDue) ++s.stopsDue;
  ch.stopDue = true;
  const uint64_t now = s.board->nowUs();
  ch.stopAtUs = ch.rose && ch.lastRiseUs + kServoMissingUs > now ? ch.lastRiseUs + kServoMissingUs : now;
  bool any = false;
  for (const State::ServoChannel& c : s.servo) any = any || c.attached;
  if (!any) s.trainRunning = false;
  runServos(s.board->nowUs());  // a servo that never pulsed stops now
}

void spendUntil(uint64_t simUs) {
  const uint64_t now = board().nowUs();
  spend(simUs > now ? simUs - now : 0);
}

uint64_t nowUs() { return board().nowUs(); }

void setMicrosOffset(uint32_t offsetUs) { st().microsOffset = offsetUs; }

void requestStop(const std::string& reason) {
  State& s = st();
  if (!s.stop) {
    s.stop = true;
    s.stopReason = reason;
  }
}

bool stopRequested() { return st().stop; }

const std::string& serialOutput() { return st().output; }

RunResult run(sim::Board& board, void (*setupFn)(), void (*loopFn)(), const RunOptions& options) {
  begin(board);
  State& s = st();
  if (!options.keepCosts) s.costs = Costs();
  s.deadlineUs = board.nowUs() + uint64_t(llround(options.seconds * 1e6));
  s.stopWhen = options.stopWhen;
  s.untilOutput = options.untilOutput;
  s.running = true;
  RunResult r;
  try {
    setupFn();
    for (;;) {
      loopFn();
      ++r.loops;
      if (options.afterLoop) options.afterLoop();
      if (options.maxLoops && r.loops >= options.maxLoops) {
        r.reason = "loop limit";
        break;
      }
      spend(s.costs.loopCallUs);
    }
  } catch (const StopSketch& stop) {
    r.reason = stop.reason;
    r.timeLimit = stop.reason == "time limit";
  } catch (const SketchHalted& h) {
    r.halted = true;
    r.reason = h.what();
  }
  s.running = false;
  s.stopWhen = nullptr;
  s.untilOutput.clear();
  s.deadlineUs = 0;
  r.simUs = board.nowUs();
  return r;
}

// Called by Serial for everything printed: keeps the run's output and watches for untilOutput.
static void recordOutput(const uint8_t* data, size_t n) {
  State& s = st();
  const size_t before = s.output.size();
  s.output.append(reinterpret_cast<const char*>(data), n);
  if (!s.untilOutput.empty() && !s.stop) {
    const size_t from = before >= s.untilOutput.size() ? before - s.untilOutput.size() + 1 : 0;
    if (s.output.find(s.untilOutput, from) != std::string::npos) requestStop("output '" + s.untilOutput + "'");
  }
}

// ---- EEPROM ----
uint16_t eepromLength() { return board().eepromSize(); }
static int eepromIndex(int idx) {
  const int n = board().eepromSize();
  return n ? ((idx % n) + n) % n : 0;
}
uint8_t eepromRead(int idx) {
  sim::Board& b = board();
  return b.eepromSize() ? b.eeprom()[eepromIndex(idx)] : 0xFF;
}
void eepromWrite(int idx, uint8_t v) {
  sim::Board& b = board();
  if (!b.eepromSize()) return;
  b.eeprom()[eepromIndex(idx)] = v;
  spend(st().costs.eepromWriteUs);
}

}  // namespace arduino_sim

using arduino_sim::board;
using arduino_sim::spend;
using arduino_sim::st;

// ---- pins ----
void pinMode(uint8_t pin, uint8_t mode) {
  if (pin < NUM_DIGITAL_PINS) {
    st().mode[pin] = mode;
    if (mode == INPUT_PULLUP) st().level[pin] = HIGH;
  }
  spend(st().costs.digitalIoUs);
}

void digitalWrite(uint8_t pin, uint8_t val) {
  if (pin < NUM_DIGITAL_PINS) st().level[pin] = val ? HIGH : LOW;
  spend(st().costs.digitalIoUs);
}

int digitalRead(uint8_t pin) {
  spend(st().costs.digitalIoUs);
  if (pin >= NUM_DIGITAL_PINS) return LOW;
  if (st().mode[pin] == OUTPUT) return st().level[pin];
  return board().digitalRead(pin) ? HIGH : LOW;
}

int analogRead(uint8_t pin) {
  const uint8_t ch = pin >= A0 ? uint8_t(pin - A0) : pin;
  int raw = 0;
  if (ch < NUM_ANALOG_INPUTS) {
    raw = board().analogRead(ch);
    // The board converts against 5 V; an internal reference scales the same voltage up.
    const uint8_t ref = st().analogRef;
    if (ref == INTERNAL1V1) raw = int(lround(raw * (5.0 / 1.1)));
    if (ref == INTERNAL2V56) raw = int(lround(raw * (5.0 / 2.56)));
    if (raw > 1023) raw = 1023;
  }
  spend(st().costs.analogReadUs);
  if (st().costs.compute) spend(st().costs.computeAnalogReadUs);  // the IR code with the reading
  return raw;
}

void analogReference(uint8_t mode) { st().analogRef = mode; }
void analogWrite(uint8_t pin, int val) {
  if (pin < NUM_DIGITAL_PINS) st().level[pin] = val > 127 ? HIGH : LOW;
  spend(st().costs.digitalIoUs);
}
unsigned long pulseIn(uint8_t, uint8_t, unsigned long timeoutUs) {
  spend(timeoutUs);
  return 0;
}
void tone(uint8_t, unsigned int, unsigned long) {}
void noTone(uint8_t) {}
void attachInterrupt(uint8_t, void (*)(void), int) {}
void detachInterrupt(uint8_t) {}

// ---- time ----
unsigned long micros() {
  if (st().costs.compute) spend(st().costs.computePollUs);  // the polling since the last clock read
  const uint64_t t = board().nowUs() + st().microsOffset;
  spend(st().costs.clockReadUs);
  uint32_t v = uint32_t(t);
  const uint32_t res = st().costs.microsResolutionUs;
  if (res > 1) v -= v % res;
  return v;
}

unsigned long millis() {
  const uint64_t t = board().nowUs() + st().microsOffset;
  spend(st().costs.clockReadUs);
  return uint32_t(t / 1000);
}

void delay(unsigned long ms) { spend(uint64_t(ms) * 1000); }
void delayMicroseconds(unsigned int us) { spend(us); }

// ---- random ----
long random(long howbig) {
  if (howbig == 0) return 0;
  return long(arduino_sim::nextRandom() % uint32_t(howbig));
}
long random(long howsmall, long howbig) {
  if (howsmall >= howbig) return howsmall;
  return random(howbig - howsmall) + howsmall;
}
void randomSeed(unsigned long seed) {
  if (seed != 0) {
    uint32_t s = uint32_t(seed % 2147483647u);
    st().rng = s ? s : 1;
  }
}
long map(long x, long in_min, long in_max, long out_min, long out_max) {
  return (x - in_min) * (out_max - out_min) / (in_max - in_min) + out_min;
}

// ---- Print ----
size_t Print::write(const uint8_t* buffer, size_t size) {
  size_t n = 0;
  while (size--) {
    if (!write(*buffer++)) break;
    ++n;
  }
  return n;
}

size_t Print::print(const __FlashStringHelper* s) { return write(reinterpret_cast<const char*>(s)); }
size_t Print::print(const char s[]) { return write(s); }
size_t Print::print(char c) { return write(uint8_t(c)); }
size_t Print::print(unsigned char n, int base) { return print((unsigned long)n, base); }
size_t Print::print(int n, int base) { return print((long)n, base); }
size_t Print::print(unsigned int n, int base) { return print((unsigned long)n, base); }
size_t Print::print(long n, int base) {
  if (base == 0) return write(uint8_t(n));
  if (base == 10) {
    if (n < 0) return print('-') + printNumber((unsigned long long)(-(long long)n), 10);
    return printNumber((unsigned long long)n, 10);
  }
  // Other bases print the two's complement, 32 bits wide as on AVR when the value fits.
  if (n < 0 && n >= INT32_MIN) return printNumber(uint32_t(int32_t(n)), uint8_t(base));
  return printNumber((unsigned long long)n, uint8_t(base));
}
size_t Print::print(unsigned long n, int base) {
  if (base == 0) return write(uint8_t(n));
  return printNumber(n, uint8_t(base));
}
size_t Print::print(double n, int digits) { return printFloat(n, uint8_t(digits)); }
size_t Print::print(const Printable& p) { return p.printTo(*this); }

size_t Print::println() { return write("\r\n"); }
size_t Print::println(const __FlashStringHelper* s) { return print(s) + println(); }
size_t Print::println(const char s[]) { return print(s) + println(); }
size_t Print::println(char c) { return print(c) + println(); }
size_t Print::println(unsigned char n, int base) { return print(n, base) + println(); }
size_t Print::println(int n, int base) { return print(n, base) + println(); }
size_t Print::println(unsigned int n, int base) { return print(n, base) + println(); }
size_t Print::println(long n, int base) { return print(n, base) + println(); }
size_t Print::println(unsigned long n, int base) { return print(n, base) + println(); }
size_t Print::println(double n, int digits) { return print(n, digits) + println(); }
size_t Print::println(const Printable& p) { return print(p) + println(); }

size_t Print::printNumber(unsigned long long n, uint8_t base) {
  if (base < 2) base = 10;
  char buf[8 * sizeof(n) + 1];
  char* p = buf + sizeof buf;
  do {
    const unsigned d = unsigned(n % base);
    n /= base;
    *--p = char(d < 10 ? '0' + d : 'A' + d - 10);
  } while (n);
  return write(reinterpret_cast<const uint8_t*>(p), size_t(buf + sizeof buf - p));
}

// Same output as the AVR core: rounding at the last digit, "nan", "inf", "ovf" beyond the range
// of unsigned long, and the arithmetic in float because double is float on AVR.
size_t Print::printFloat(double number, uint8_t digits) {
  float x = float(number);
  if (std::isnan(x)) return print("nan");
  if (std::isinf(x)) return print("inf");
  if (x > 4294967040.0f || x < -4294967040.0f) return print("ovf");
  size_t n = 0;
  if (x < 0.0f) {
    n += print('-');
    x = -x;
  }
  float rounding = 0.5f;
  for (uint8_t i = 0; i < digits; ++i) rounding /= 10.0f;
  x += rounding;
  const uint32_t whole = uint32_t(x);
  float rest = x - float(whole);
  n += print((unsigned long)whole);
  if (digits > 0) n += print('.');
  while (digits-- > 0) {
    rest *= 10.0f;
    const unsigned d = unsigned(rest);
    n += print(d);
    rest -= float(d);
  }
  return n;
}

// ---- Stream ----
int Stream::timedRead() {
  const uint64_t start = arduino_sim::nowUs();
  for (;;) {
    const int c = read();
    if (c >= 0) return c;
    if (arduino_sim::nowUs() - start >= uint64_t(timeoutMs_) * 1000) return -1;
    spend(1000);  // nothing yet: look again in a millisecond
  }
}

int Stream::timedPeek() {
  const uint64_t start = arduino_sim::nowUs();
  for (;;) {
    const int c = peek();
    if (c >= 0) return c;
    if (arduino_sim::nowUs() - start >= uint64_t(timeoutMs_) * 1000) return -1;
    spend(1000);
  }
}

size_t Stream::readBytes(char* buffer, size_t length) {
  size_t n = 0;
  while (n < length) {
    const int c = timedRead();
    if (c < 0) break;
    buffer[n++] = char(c);
  }
  return n;
}

size_t Stream::readBytesUntil(char terminator, char* buffer, size_t length) {
  size_t n = 0;
  while (n < length) {
    const int c = timedRead();
    if (c < 0 || c == terminator) break;
    buffer[n++] = char(c);
  }
  return n;
}

long Stream::parseInt() {
  int c;
  for (;;) {  // skip what cannot start a number
    c = timedPeek();
    if (c < 0) return 0;
    if (c == '-' || isdigit(c)) break;
    read();
  }
  bool negative = false;
  if (c == '-') {
    negative = true;
    read();
  }
  long v = 0;
  for (;;) {
    c = timedPeek();
    if (c < 0 || !isdigit(c)) break;
    v = v * 10 + (c - '0');
    read();
  }
  return negative ? -v : v;
}

// ---- HardwareSerial ----
void HardwareSerial::begin(unsigned long baud, uint8_t) {
  baud_ = baud;
  txEndNs_ = board().nowUs() * 1000;
}

void HardwareSerial::end() {
  flush();
  baud_ = 0;
}

void HardwareSerial::resetForRun() {
  baud_ = 0;
  txEndNs_ = 0;
  rxHead_ = rxCount_ = 0;
}

void HardwareSerial::pull() {
  sim::Board& b = board();
  while (rxCount_ < sizeof rx_) {
    const int c = b.serialRead();
    if (c < 0) break;
    rx_[(rxHead_ + rxCount_) % sizeof rx_] = uint8_t(c);
    ++rxCount_;
  }
}

int HardwareSerial::available() {
  spend(st().costs.serialCallUs);
  pull();
  return rxCount_;
}

int HardwareSerial::peek() {
  spend(st().costs.serialCallUs);
  pull();
  return rxCount_ ? rx_[rxHead_] : -1;
}

int HardwareSerial::read() {
  spend(st().costs.serialCallUs);
  pull();
  if (!rxCount_) return -1;
  const uint8_t c = rx_[rxHead_];
  rxHead_ = uint8_t((rxHead_ + 1) % sizeof rx_);
  --rxCount_;
  return c;
}

int HardwareSerial::availableForWrite() {
  if (!baud_ || !st().costs.serialTiming) return 64;
  const uint64_t nowNs = board().nowUs() * 1000;
  if (txEndNs_ <= nowNs) return 64;
  const uint64_t byteNs = 10000000000ull / baud_;
  const uint64_t queued = (txEndNs_ - nowNs + byteNs - 1) / byteNs;
  return queued >= 64 ? 0 : int(64 - queued);
}

void HardwareSerial::flush() {
  if (baud_ && st().costs.serialTiming) arduino_sim::spendUntil((txEndNs_ + 999) / 1000);
}

size_t HardwareSerial::write(uint8_t c) { return write(&c, 1); }

size_t HardwareSerial::write(const uint8_t* buffer, size_t size) {
  if (!size) return 0;
  sim::Board& b = board();
  b.serialWrite(reinterpret_cast<const char*>(buffer), size);
  arduino_sim::recordOutput(buffer, size);
  if (baud_ && st().costs.serialTiming) {
    // 10 bits per byte (8N1). The UART sends queued bytes back to back; the sketch waits only
    // while more than the 64-byte buffer is queued.
    const uint64_t byteNs = 10000000000ull / baud_;
    const uint64_t nowNs = b.nowUs() * 1000;
    txEndNs_ = (txEndNs_ > nowNs ? txEndNs_ : nowNs) + size * byteNs;
    const uint64_t bufferNs = 64 * byteNs;
    if (txEndNs_ > nowNs + bufferNs) arduino_sim::spendUntil((txEndNs_ - bufferNs + 999) / 1000);
  }
  return size;
}

// ---- TwoWire ----
using encoderless::Status;

void TwoWire::begin() {
  clockHz_ = 100000;
  pending_ = false;
  rxLen_ = rxPos_ = 0;
  txLen_ = 0;
  transmitting_ = false;
}
void TwoWire::begin(uint8_t) { begin(); }
void TwoWire::end() { begin(); }
void TwoWire::setClock(uint32_t hz) { clockHz_ = hz ? hz : 100000; }
void TwoWire::setWireTimeout(uint32_t timeoutUs, bool) {
  timeoutUs_ = timeoutUs;
  timeoutFlag_ = false;
}
bool TwoWire::getWireTimeoutFlag() { return timeoutFlag_; }
void TwoWire::clearWireTimeoutFlag() { timeoutFlag_ = false; }

void TwoWire::resetForRun() {
  begin();
  timeoutUs_ = 0;
  timeoutFlag_ = false;
  busyNs_ = 0;
}

void TwoWire::spendBytes(size_t n) {
  const uint64_t ns = n * (9000000000ull / clockHz_ + st().costs.i2cByteExtraNs);
  busyNs_ += ns;
  arduino_sim::spendNs(ns);
}

// Code for a FakeI2cBus status, and the time a failure costs. A timeout without setWireTimeout()
// would hang real Wire forever: the run is stopped with the reason.
uint8_t TwoWire::codeFor(int status, uint8_t addr) {
  switch (Status(status)) {
    case Status::Ok: return 0;
    case Status::BusNack: return board().i2c().device(addr) ? 3 : 2;
    case Status::BusTimeout:
      if (!timeoutUs_)
        throw arduino_sim::SketchHalted(
            "Wire: the I2C bus is stuck and no Wire.setWireTimeout() was set; real Wire would hang here");
      spend(timeoutUs_);
      timeoutFlag_ = true;
      return 5;
    default: return 4;
  }
}

void TwoWire::flushPendingSelect() {
  if (!pending_) return;
  pending_ = false;
  board().i2c().write(pendingAddr_, pendingReg_, nullptr, 0);
}

void TwoWire::beginTransmission(uint8_t address) {
  flushPendingSelect();
  transmitting_ = true;
  txAddr_ = address;
  txLen_ = 0;
}

size_t TwoWire::write(uint8_t data) {
  if (!transmitting_) return 0;  // slave mode: not simulated
  if (txLen_ >= BUFFER_LENGTH) {
    setWriteError();
    return 0;
  }
  tx_[txLen_++] = data;
  return 1;
}

size_t TwoWire::write(const uint8_t* data, size_t quantity) {
  size_t n = 0;
  while (n < quantity && write(data[n])) ++n;
  return n;
}

uint8_t TwoWire::endTransmission(uint8_t sendStop) {
  transmitting_ = false;
  encoderless::fakes::FakeI2cBus& bus = board().i2c();
  const uint8_t len = txLen_;
  txLen_ = 0;
  if (len == 1 && !sendStop) {
    // A register select for a repeated-start read: the read happens in requestFrom(), as one
    // FakeI2cBus::read(). An absent device or a stuck bus is reported now, as Wire would.
    if (bus.stuck()) return codeFor(int(Status::BusTimeout), txAddr_);
    if (!bus.device(txAddr_)) {
      spendBytes(1);
      return 2;
    }
    pending_ = true;
    pendingAddr_ = txAddr_;
    pendingReg_ = tx_[0];
    spendBytes(2);
    return 0;
  }
  Status s;
  if (len == 0) {
    s = bus.probe(txAddr_);
  } else {
    s = bus.write(txAddr_, tx_[0], tx_ + 1, uint8_t(len - 1));
  }
  spendBytes(s == Status::Ok ? size_t(len) + 1 : 1);
  return codeFor(int(s), txAddr_);
}

uint8_t TwoWire::requestFrom(uint8_t address, uint8_t quantity, uint32_t iaddress, uint8_t isize, uint8_t) {
  if (isize > 0) {
    beginTransmission(address);
    if (isize > 3) isize = 3;
    while (isize-- > 0) write(uint8_t(iaddress >> (isize * 8)));
    endTransmission(uint8_t(0));
  }
  if (quantity > BUFFER_LENGTH) quantity = BUFFER_LENGTH;
  encoderless::fakes::FakeI2cBus& bus = board().i2c();
  Status s;
  bool fifo = false;
  if (pending_ && pendingAddr_ == address) {
    s = bus.read(address, pendingReg_, rx_, quantity);
    fifo = pendingReg_ == arduino_sim::Costs::kFifoRegister;
  } else {
    flushPendingSelect();
    s = bus.readCurrent(address, rx_, quantity);
  }
  pending_ = false;
  rxPos_ = 0;
  rxLen_ = 0;
  const arduino_sim::Costs& c = st().costs;
  if (c.compute) spend(c.computeI2cReadUs);
  if (s == Status::Ok) {
    spendBytes(size_t(quantity) + 1);
    rxLen_ = quantity;
    if (c.compute && fifo) spend(c.computeFifoReadUs);  // the samples' work, once they are in
    return quantity;
  }
  spendBytes(1);
  codeFor(int(s), address);
  return 0;
}

int TwoWire::available() { return rxLen_ - rxPos_; }
int TwoWire::read() { return rxPos_ < rxLen_ ? rx_[rxPos_++] : -1; }
int TwoWire::peek() { return rxPos_ < rxLen_ ? rx_[rxPos_] : -1; }

// ---- Servo ----
static uint8_t gServoCount = 0;

Servo::Servo() : channel_(gServoCount < MAX_SERVOS ? gServoCount++ : INVALID_SERVO) {}

uint8_t Servo::attach(int pin) { return attach(pin, MIN_PULSE_WIDTH, MAX_PULSE_WIDTH); }

uint8_t Servo::attach(int pin, int minUs, int maxUs) {
  if (channel_ == INVALID_SERVO) return INVALID_SERVO;
  if (minUs >= 1 && maxUs <= 4000 && minUs < maxUs) {
    minUs_ = uint16_t(minUs);
    maxUs_ = uint16_t(maxUs);
  }
  pin_ = uint8_t(pin);
  attached_ = true;
  if (pulseUs_ < minUs_) pulseUs_ = minUs_;
  if (pulseUs_ > maxUs_) pulseUs_ = maxUs_;
  if (arduino_sim::attached()) {
    if (pin_ < NUM_DIGITAL_PINS) st().mode[pin_] = OUTPUT;
    (void)board();
    arduino_sim::attachServo(channel_, pin_, pulseUs_);
  }
  return channel_;
}

void Servo::detach() {
  if (!attached_) return;
  attached_ = false;
  if (arduino_sim::attached()) {
    (void)board();
    arduino_sim::detachServo(channel_, pin_);
  }
}

void Servo::write(int value) {
  if (value < MIN_PULSE_WIDTH) {
    if (value < 0) value = 0;
    if (value > 180) value = 180;
    value = int(map(value, 0, 180, minUs_, maxUs_));
  }
  writeMicroseconds(value);
}

// The compute model's servo charges (Costs), per servo command, written or repeated: the first
// command of a step (one not right after another servo command: some other Arduino call came
// between, progressCount() moved) brings the step's computation, a control step's when the
// previous step commanded at most controlLoopGapUs ago, a lone command's otherwise; each further
// command of the step the other side's. So a step is charged once whether it writes both servos,
// one, or none (ServoPin skips a width it is already sending and calls repeatMicroseconds()).
static void chargeServoCommand() {
  arduino_sim::State& s = st();
  if (arduino_sim::progressCount() == s.servoProgress) {
    spend(s.costs.computeServoSideUs);
    return;
  }
  const uint64_t now = arduino_sim::nowUs();
  const bool loop = s.servoStepSeen && now - s.servoStepUs <= s.costs.controlLoopGapUs;
  spend(loop ? s.costs.computeControlStepUs : s.costs.computeCommandUs);
  s.servoStepUs = now;
  s.servoStepSeen = true;
}

void Servo::writeMicroseconds(int us) {
  if (channel_ == INVALID_SERVO) return;
  if (us < minUs_) us = minUs_;
  if (us > maxUs_) us = maxUs_;
  const bool charge = arduino_sim::attached() && st().costs.compute;
  const bool held = attached_ && arduino_sim::attached() && arduino_sim::holdTrainStart(channel_);
  if (charge) chargeServoCommand();
  pulseUs_ = uint16_t(us);
  if (attached_ && arduino_sim::attached()) arduino_sim::sendServo(channel_, pin_, pulseUs_);
  if (held) arduino_sim::servoTrainRestarted();
  if (charge) {
    spend(st().costs.computeServoCallUs);
    st().servoProgress = arduino_sim::progressCount();
  }
}

void Servo::repeatMicroseconds(int) {
  if (channel_ == INVALID_SERVO || !arduino_sim::attached() || !st().costs.compute) return;
  chargeServoCommand();
  st().servoProgress = arduino_sim::progressCount();
}

int Servo::read() {
  const int span = maxUs_ - minUs_;
  return int((long(readMicroseconds() - minUs_) * 180 + span / 2) / span);
}

int Servo::readMicroseconds() { return channel_ == INVALID_SERVO ? 0 : pulseUs_; }

bool Servo::attached() { return attached_; }
