// The native runtime's compute model (the sketch's own computation charged in AVR-measured
// amounts at the Arduino call that follows it) and servo-pulse model (a width acts when its pulse
// has ended), on a BareBoard: each charge where arduino_sim.h says, the switches, determinism.
#define DOCTEST_STRINGIFY(...) ::doctest::toString(__VA_ARGS__)
#include <doctest/doctest.h>

#include <stdlib.h>

#include <vector>

#include "arduino_sim.h"
#include "bare_board.h"
#include "encoderless/arduino/servo_pin.h"
#include "fakes/fake_i2c_bus.h"
// The Arduino headers last: their AVR-style macros (min, max, abs...) stay defined from here on.
#include <Arduino.h>
#include <Servo.h>
#include <Wire.h>

using arduino_sim::BareBoard;

namespace {

struct Regs : encoderless::fakes::I2cDeviceModel {
  uint8_t r[256] = {};
  uint8_t ptr = 0;
  void selectRegister(uint8_t reg) override { ptr = reg; }
  void writeByte(uint8_t v) override { r[ptr++] = v; }
  uint8_t readByte() override { return r[ptr++]; }
};

// Sets the two model switches for one test and restores the costs afterwards.
struct Models {
  arduino_sim::Costs saved = arduino_sim::costs();
  Models(bool compute, bool pulse) {
    arduino_sim::costs() = arduino_sim::Costs();
    arduino_sim::costs().compute = compute;
    arduino_sim::costs().servoPulse = pulse;
  }
  ~Models() { arduino_sim::costs() = saved; }
};

// A bare board with a register device at 0x68 and Wire at 400 kHz, attached for one test.
struct WireRig {
  BareBoard b;
  Regs dev;
  WireRig() {
    b.i2c().attach(0x68, &dev);
    arduino_sim::begin(b);
    Wire.begin();
    Wire.setClock(400000);
  }
  ~WireRig() { arduino_sim::end(); }
};

void registerRead(uint8_t reg = 0x72) {
  Wire.beginTransmission(0x68);
  Wire.write(reg);
  Wire.endTransmission(false);
  Wire.requestFrom(0x68, 2);
}

}  // namespace

TEST_CASE("EL_SIM_COMPUTE and EL_SIM_SERVO_PULSE switch the models; on when unset") {
  unsetenv("EL_SIM_COMPUTE");
  unsetenv("EL_SIM_SERVO_PULSE");
  CHECK(arduino_sim::Costs().compute);
  CHECK(arduino_sim::Costs().servoPulse);
  for (const char* off : {"0", "off", "OFF", "false", "no"}) {
    setenv("EL_SIM_COMPUTE", off, 1);
    CHECK_FALSE(arduino_sim::Costs().compute);
    CHECK(arduino_sim::Costs().servoPulse);
  }
  setenv("EL_SIM_COMPUTE", "1", 1);
  setenv("EL_SIM_SERVO_PULSE", "0", 1);
  CHECK(arduino_sim::Costs().compute);
  CHECK_FALSE(arduino_sim::Costs().servoPulse);
  unsetenv("EL_SIM_COMPUTE");
  unsetenv("EL_SIM_SERVO_PULSE");
}

TEST_CASE("compute model: each requestFrom costs the driver's work on top of the bus time") {
  for (bool compute : {false, true}) {
    Models m(compute, false);
    WireRig w;
    registerRead();
    // (2 + 3 bytes) x 25 µs of bus, and with the model the driver's work.
    CHECK(w.b.nowUs() == 125u + (compute ? arduino_sim::costs().computeI2cReadUs : 0u));
  }
}

TEST_CASE("compute model: a FIFO data read also costs its samples' work, other reads do not") {
  Models m(true, false);
  const arduino_sim::Costs& c = arduino_sim::costs();
  REQUIRE(c.computeFifoReadUs > 0u);
  WireRig w;
  registerRead(0x72);  // FIFO_COUNT
  const uint64_t count = w.b.nowUs();
  registerRead(arduino_sim::Costs::kFifoRegister);
  CHECK(w.b.nowUs() - count == count + c.computeFifoReadUs);
  const uint64_t fifo = w.b.nowUs();
  registerRead(0x3A);  // INT_STATUS: a register read like the count's
  CHECK(w.b.nowUs() - fifo == count);
}

TEST_CASE("compute model: each micros() brings the polling since the last clock read, before the read") {
  for (bool compute : {false, true}) {
    Models m(compute, false);
    const arduino_sim::Costs& c = arduino_sim::costs();
    REQUIRE(c.computePollUs > 0u);
    BareBoard b;
    arduino_sim::begin(b);
    const uint32_t poll = compute ? c.computePollUs : 0u;
    const unsigned long t = micros();
    CHECK(t == poll - poll % c.microsResolutionUs);  // read after the polling
    CHECK(b.nowUs() == poll + c.clockReadUs);
    (void)millis();  // the library polls with micros(): millis() stays the bare clock read
    CHECK(b.nowUs() == poll + 2u * c.clockReadUs);
    arduino_sim::end();
  }
}

TEST_CASE("compute model: an analogRead costs the IR code's work after the conversion") {
  for (bool compute : {false, true}) {
    Models m(compute, false);
    const arduino_sim::Costs& c = arduino_sim::costs();
    REQUIRE(c.computeAnalogReadUs > 0u);
    BareBoard b;
    arduino_sim::begin(b);
    (void)analogRead(A0);
    CHECK(b.nowUs() == c.analogReadUs + (compute ? c.computeAnalogReadUs : 0u));
    arduino_sim::end();
  }
}

TEST_CASE("compute model: a control step is charged once whether it writes both servos, one or none") {
  for (bool compute : {false, true}) {
    Models m(compute, false);
    const arduino_sim::Costs& c = arduino_sim::costs();
    BareBoard b;
    arduino_sim::begin(b);
    // Through ServoPin, as the library writes: it skips a width already being sent.
    encoderless::ServoPin<Servo> left(7), right(6);
    const std::vector<BareBoard::ServoEvent>& log = b.servoLog();
    left.writeMicroseconds(1500);  // attaches and writes: the first command, after no loop
    right.writeMicroseconds(1500);
    delay(5);
    // Widths per step: both new, left new, right new, none new (three times), both new.
    const uint16_t widths[][2] = {{1510, 1490}, {1520, 1490}, {1520, 1480}, {1520, 1480},
                                  {1520, 1480}, {1520, 1480}, {1530, 1470}};
    size_t writes = 0;
    for (const auto& w : widths) {
      (void)micros();  // the sensor reads of a step
      const uint64_t t0 = b.nowUs();
      const size_t logged = log.size();
      left.writeMicroseconds(w[0]);
      right.writeMicroseconds(w[1]);
      const size_t written = log.size() - logged;
      writes += written;
      const uint64_t spent = b.nowUs() - t0;
      if (compute)
        CHECK(spent == c.computeControlStepUs + c.computeServoSideUs + written * c.computeServoCallUs);
      else
        CHECK(spent == 0u);
      delay(5);
    }
    CHECK(writes == 2u + 1u + 1u + 0u + 2u);  // the repeats reached no servo
    CHECK(b.lastPulseUs(7) == 1530);
    CHECK(b.lastPulseUs(6) == 1470);
    // A pause longer than controlLoopGapUs: the next step, a repeat of both, is a lone command.
    delay(100);
    (void)micros();
    const uint64_t t1 = b.nowUs();
    left.writeMicroseconds(1530);
    right.writeMicroseconds(1470);
    CHECK(b.nowUs() - t1 == (compute ? c.computeCommandUs + c.computeServoSideUs : 0u));
    arduino_sim::end();
  }
}

TEST_CASE("compute model: a control step's writes come after its computation, a lone command's after less") {
  Models m(true, false);
  const arduino_sim::Costs& c = arduino_sim::costs();
  BareBoard b;
  arduino_sim::begin(b);
  Servo left, right;
  left.attach(7);  // attach starts the pulses at once: no computation charged
  right.attach(6);
  CHECK(b.nowUs() == 0u);
  (void)micros();  // the sensor reads of a step
  const uint64_t t0 = b.nowUs();
  left.writeMicroseconds(1600);  // first write after a pause: a command
  right.writeMicroseconds(1400);  // right after it: the other side
  const std::vector<BareBoard::ServoEvent>& log = b.servoLog();
  REQUIRE(log.size() == 4u);
  CHECK(log[2].timeUs == t0 + c.computeCommandUs);
  CHECK(log[3].timeUs == log[2].timeUs + c.computeServoCallUs + c.computeServoSideUs);
  CHECK(b.nowUs() == log[3].timeUs + c.computeServoCallUs);
  // The next step 5 ms later: a control loop runs, its step's computation is charged.
  delay(5);
  const uint64_t t1 = b.nowUs();
  left.writeMicroseconds(1610);
  right.writeMicroseconds(1390);
  REQUIRE(log.size() == 6u);
  CHECK(log[4].timeUs == t1 + c.computeControlStepUs);
  CHECK(log[5].timeUs == log[4].timeUs + c.computeServoCallUs + c.computeServoSideUs);
  // After a pause longer than controlLoopGapUs a write is a command again.
  delay(100);
  const uint64_t t2 = b.nowUs();
  left.writeMicroseconds(1500);
  REQUIRE(log.size() == 7u);
  CHECK(log[6].timeUs == t2 + c.computeCommandUs);
  CHECK(c.computeCommandUs != c.computeControlStepUs);  // else the checks above could not tell them apart
  arduino_sim::end();
}

TEST_CASE("compute model off: servo writes and register reads are free as before") {
  Models m(false, false);
  BareBoard b;
  arduino_sim::begin(b);
  Servo s;
  s.attach(7);
  s.writeMicroseconds(1600);
  s.writeMicroseconds(1700);
  CHECK(b.nowUs() == 0u);
  CHECK(b.lastPulseUs(7) == 1700);
  arduino_sim::end();
}

namespace {

// A bare board that says where the pulse train's frames go.
struct PhasedBoard : BareBoard {
  uint32_t phaseUs = 0;
  uint32_t servoFramePhaseUs() const override { return phaseUs; }
};

// The times (µs) and widths the Servo library's timer gives: frames kFrame apart from
// `firstFrame`, channel k rising where channel k-1 falls, each pulse as wide as its channel was at
// its rise, ending at rise + width.
struct TrainPulse {
  uint64_t endUs;
  uint8_t pin;
  uint16_t us;
};

}  // namespace

TEST_CASE("servo pulse: the Servo library's pulse train, each pulse acting at its end with the width it had at its rise") {
  Models m(false, true);
  PhasedBoard b;
  arduino_sim::begin(b);
  const std::vector<BareBoard::ServoEvent>& log = b.servoLog();
  Servo left, right;  // channels in the order made: left first
  delay(3);
  right.attach(6);  // attached first, but the second channel: it still pulses after the left one
  left.attach(7);
  left.writeMicroseconds(1300);
  // The timer started at the first attach (3 ms): its first frame 50 µs later.
  const uint64_t f0 = 3050;
  delay(1);
  CHECK(log.empty());
  delayMicroseconds(400);  // 4.4 ms: the left pulse (1300, set before the frame) has ended
  REQUIRE(log.size() == 1u);
  CHECK(log[0].timeUs == f0 + 1300);
  CHECK(log[0].pin == 7);
  CHECK(log[0].pulseUs == 1300);
  // Now the right channel's pulse is rising (1500 since its attach): a write during it is for its
  // next pulse, and the left one's next rise takes its new width.
  right.writeMicroseconds(1700);
  left.writeMicroseconds(1600);
  const uint64_t f4 = f0 + 80000;
  arduino_sim::spendUntil(f4 + 500);  // the fifth frame's left pulse (1600) is rising
  const std::vector<TrainPulse> want = {
      {f0 + 1300, 7, 1300},          {f0 + 1300 + 1500, 6, 1500},
      {f0 + 20000 + 1600, 7, 1600},  {f0 + 20000 + 1600 + 1700, 6, 1700},
      {f0 + 40000 + 1600, 7, 1600},  {f0 + 40000 + 1600 + 1700, 6, 1700},
      {f0 + 60000 + 1600, 7, 1600},  {f0 + 60000 + 1600 + 1700, 6, 1700}};
  REQUIRE(log.size() == want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    CAPTURE(i);
    CHECK(log[i].timeUs == want[i].endUs);
    CHECK(log[i].pin == want[i].pin);
    CHECK(log[i].pulseUs == want[i].us);
  }
  // A detach while the left pulse is rising cuts it (the servo never sees it); the servo stops
  // when its next pulse is missing (1.1 frames after its last rise), the right one goes on in its
  // slot (the left channel's width still counts before it).
  left.writeMicroseconds(1000);
  left.detach();
  arduino_sim::spendUntil(f4 + 22000 - 1);
  REQUIRE(log.size() == want.size() + 1);
  CHECK(log.back().timeUs == f4 + 1600 + 1700);  // the right one
  CHECK(log.back().pin == 6);
  arduino_sim::spendUntil(f4 + 22000);
  REQUIRE(log.size() == want.size() + 2);
  CHECK(log.back().timeUs == f4 + 22000);
  CHECK(log.back().pin == 7);
  CHECK(log.back().pulseUs == 0);  // the stop
  CHECK(b.lastPulseUs(7) == 0);
  arduino_sim::end();
}

TEST_CASE("servo pulse: the board's frame phase delays the first frame; a restart after all detached starts a new frame grid") {
  Models m(false, true);
  PhasedBoard b;
  b.phaseUs = 7000;
  arduino_sim::begin(b);
  const std::vector<BareBoard::ServoEvent>& log = b.servoLog();
  Servo s;
  s.attach(7);  // at 0: the library's first frame at 50 µs, this board's 7 ms later
  delay(10);
  REQUIRE(log.size() == 1u);
  CHECK(log[0].timeUs == 7050u + 1500u);
  arduino_sim::spendUntil(30000);
  s.detach();
  arduino_sim::spendUntil(60000);
  REQUIRE(log.size() == 3u);  // the pulse of the frame at 27.05 ms, then the stop 22 ms after it
  CHECK(log[1].timeUs == 27050u + 1500u);
  CHECK(log[2].timeUs == 27050u + 22000u);
  CHECK(log[2].pulseUs == 0);
  s.attach(7);  // the timer starts again: frames from 60.05 + 7 ms
  arduino_sim::spendUntil(70000);
  REQUIRE(log.size() == 4u);
  CHECK(log[3].timeUs == 60000u + 50u + 7000u + 1500u);
  arduino_sim::end();
}

TEST_CASE("both models: a servo started from stop pulses with its first width, after the computation") {
  Models m(true, true);
  const arduino_sim::Costs& c = arduino_sim::costs();
  BareBoard b;
  arduino_sim::begin(b);
  Servo s;
  s.writeMicroseconds(1700);  // an old width (e.g. the last before a stop)
  delay(100);                 // a pause: the start is a lone command
  (void)micros();
  const uint64_t t0 = b.nowUs();
  // What ServoPin does for a start: attach, then the command's write at once. On the AVR the
  // computation charged at the write came before the attach, so the timer's first frame comes
  // 50 us after that computation and already has the new width.
  s.attach(7);
  s.writeMicroseconds(1300);
  delay(5);
  REQUIRE(b.servoLog().size() == 1u);
  CHECK(b.servoLog()[0].timeUs == t0 + c.computeCommandUs + 50u + 1300u);
  CHECK(b.servoLog()[0].pulseUs == 1300);
  arduino_sim::end();
}

TEST_CASE("servo pulse off: widths and stops reach the board at once") {
  Models m(false, false);
  BareBoard b;
  arduino_sim::begin(b);
  Servo s;
  s.attach(7);
  delay(1);
  s.writeMicroseconds(1800);
  REQUIRE(b.servoLog().size() == 2u);
  CHECK(b.servoLog()[0].timeUs == 0u);
  CHECK(b.servoLog()[1].timeUs == 1000u);
  CHECK(b.servoLog()[1].pulseUs == 1800);
  s.detach();
  REQUIRE(b.servoLog().size() == 3u);
  CHECK(b.servoLog()[2].timeUs == 1000u);
  CHECK(b.servoLog()[2].pulseUs == 0);
  arduino_sim::end();
}

namespace {
Servo* gLeft = nullptr;
Servo* gRight = nullptr;
uint8_t gStep = 0;
void stepSetup() {
  Wire.begin();
  Wire.setClock(400000);
  gLeft->attach(7);
  gRight->attach(6);
}
void stepLoop() {  // a toy control loop: read, compute, write both, every 5 ms
  registerRead();
  ++gStep;
  gLeft->writeMicroseconds(1500 + (gStep % 7) * 10);
  gRight->writeMicroseconds(1500 - (gStep % 5) * 10);
  delay(5);
}
std::vector<BareBoard::ServoEvent> runToyLoop() {
  BareBoard b;
  Regs dev;
  b.i2c().attach(0x68, &dev);
  Servo left, right;  // fresh ones: a Servo keeps its last width from run to run, as on a board
  gLeft = &left;
  gRight = &right;
  gStep = 0;
  arduino_sim::RunOptions o;
  o.seconds = 0.5;
  arduino_sim::run(b, stepSetup, stepLoop, o);
  return b.servoLog();
}
}  // namespace

TEST_CASE("both models: the same sketch gives the same servo timeline every run") {
  Models m(true, true);
  const std::vector<BareBoard::ServoEvent> a = runToyLoop(), b = runToyLoop();
  REQUIRE(a.size() >= 48u);  // the pulse train: two pulses per 20 ms frame over 0.5 s
  REQUIRE(a.size() == b.size());
  bool same = true, widths = false;
  for (size_t i = 0; i < a.size(); ++i) {
    same = same && a[i].timeUs == b[i].timeUs && a[i].pin == b[i].pin && a[i].pulseUs == b[i].pulseUs;
    widths = widths || (a[i].pulseUs != 1500 && a[i].pulseUs != 0);
  }
  CHECK(same);
  CHECK(widths);  // the loop's widths reached the board
  // Each step takes its computation: the loop period is longer (fewer writes) than without it.
  Models computeOnly(true, false);
  const std::vector<BareBoard::ServoEvent> d = runToyLoop();
  Models off(false, false);
  const std::vector<BareBoard::ServoEvent> c = runToyLoop();
  CHECK(d.size() > 150u);
  CHECK(c.size() > d.size());
}
