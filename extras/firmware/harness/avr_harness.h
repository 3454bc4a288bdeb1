// Firmware in the loop: runs an Arduino ELF on a simulated ATmega328P (Uno) or ATmega2560 (Mega)
// at 16 MHz with libsimavr, wired to a sim::Board (the virtual robot, or a simpler test board):
// UART0 to stdout, ADC conversions answered from Board::analogRead, servo pulses measured from pin
// edges and fed to Board::servoPulse at their falling edges, a TWI slave that routes bytes to the
// I2C device models on Board::i2c(), digital inputs driven from Board::digitalRead, EEPROM
// persisted in a file, and simulated time taken from the cycle counter. Host-only (C++17).
#ifndef ENCODERLESS_FIRMWARE_AVR_HARNESS_H
#define ENCODERLESS_FIRMWARE_AVR_HARNESS_H

#include <stdint.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "board.h"
#include "pin_map.h"

struct avr_t;
struct avr_irq_t;

namespace firmware {

struct HarnessOptions {
  BoardKind board = BoardKind::Mega;
  std::string elf;
  double seconds = 10.0;            // limit of simulated time
  std::string until;                // stop after a UART line containing this ("" = no marker)
  std::string eepromFile;           // loaded before the run (if it exists), saved after ("" = none)
  std::vector<uint8_t> servoPins{7, 6};  // Arduino pins whose pulses go to Board::servoPulse
  // Board::servoStop once no pulse has risen for this many frame periods (the pin's measured
  // rising-edge period, 20 ms until one is seen): a servo stops driving when its next pulse is
  // missing, so a little over one frame.
  double servoTimeoutFrames = 1.1;
  // Pulses shorter than this are runts (e.g. a pulse cut short by a detach): counted, not sent.
  double servoMinUs = 500;
  std::vector<uint8_t> inputPins;   // Arduino pins driven from Board::digitalRead every tick
  std::vector<uint8_t> profilePins;  // Arduino pins whose high intervals are timed (cycles)
  std::vector<std::string> profileSymbols;  // functions timed from entry to return (cycles)
  std::string stepSymbol;           // marks the profile-pin intervals in which this function ran
  int stepPin = -1;                 // a rising edge here marks the last finished profile-pin interval
  std::string sendText;             // bytes fed to UART0 RX, one per ms, from simulated time sendAtS
  double sendAtS = 0.0;
  std::string uartPrefix;           // printed before every UART line
  bool echoUart = true;             // print UART lines on stdout
  uint32_t tickUs = 250;            // period of the world/input/servo-timeout tick
  std::string pulsesCsv;            // every servo pulse as time_s,pin,width_us ("" = none)
  std::function<void(uint64_t nowUs)> onTick;  // called every tick after the world advanced
  bool pcProfile = false;           // cycles per function (inside profile-pin intervals if any)
};

/// Pulse widths seen on one servo pin.
struct PulseStats {
  uint32_t count = 0;
  double lastUs = 0, minUs = 0, maxUs = 0, sumUs = 0;
  double lastPeriodUs = 0;          // rising edge to rising edge
  uint32_t stops = 0;               // times Board::servoStop was called (pulses ceased)
  uint32_t runts = 0;               // pulses shorter than HarnessOptions::servoMinUs (not sent)
  std::map<long, uint32_t> widthsUs;  // histogram by width rounded to 1 us
};

/// High intervals on one profiling pin, in CPU cycles, with the TWI bus busy time inside each.
// simavr's TWI takes 9 SCL periods per data byte and per SLA+R, but no time for SLA+W, START or
// STOP; twiMissingCycles adds those back (9 bits per SLA+W, one per START and STOP) at the bit rate
// the firmware set (TWBR, TWPS), so a real bus is about highCycles + twiMissingCycles.
struct ProfileStats {
  std::vector<uint64_t> highCycles;
  std::vector<uint64_t> twiCycles;
  std::vector<uint64_t> twiMissingCycles;
  std::vector<uint64_t> riseCycles;
  std::vector<uint8_t> stepped;     // per interval: HarnessOptions::stepSymbol was entered in it
};

struct RunResult {
  enum class End { TimeLimit, Marker, Crashed, Done } end = End::TimeLimit;
  uint64_t cycles = 0;
  double simulatedS = 0, wallS = 0, cpuS = 0;
  uint32_t adcConversions = 0;
  uint32_t twiStarts = 0, twiNacks = 0, twiWrites = 0, twiReads = 0, twiStops = 0;
  uint64_t twiBusyCycles = 0;
  uint64_t twiMissingCycles = 0;    // see ProfileStats
  uint32_t uartLines = 0;
  uint32_t simavrErrors = 0;
  // The stack's deepest point: RAM above the static data (__heap_start) is painted before the run
  // and the lowest byte written is looked for after it (interrupts included). 0 if unknown.
  uint32_t stackPeakBytes = 0;   // RAMEND + 1 - lowest written address
  uint32_t stackRoomBytes = 0;   // RAMEND + 1 - __heap_start: what the stack may use at most
  std::map<uint8_t, PulseStats> pulses;
  struct Pulse {
    uint64_t riseCycle;
    uint8_t pin;
    double widthUs;
  };
  std::vector<Pulse> pulseLog;      // filled only when HarnessOptions::pulsesCsv is set
  std::map<uint8_t, ProfileStats> profiles;
  std::map<std::string, ProfileStats> symbolProfiles;  // keyed by the name asked for
  std::vector<std::pair<std::string, uint64_t>> pcProfile;  // function (demangled), cycles; largest first
  uint64_t pcProfileCycles = 0;     // cycles the PC profile covers
  std::vector<std::pair<std::string, uint64_t>> pcProfileSteps;  // the same, step intervals only
  uint64_t pcProfileStepCycles = 0;
  double simulatedMHz() const { return wallS > 0 ? cycles / wallS / 1e6 : 0; }
  /// Per second of this process's CPU time (steadier than wall time on a shared machine).
  double simulatedMHzCpu() const { return cpuS > 0 ? cycles / cpuS / 1e6 : 0; }
  const char* endName() const;
};

class AvrHarness {
 public:
  AvrHarness(sim::Board& board, const HarnessOptions& opt);
  ~AvrHarness();
  AvrHarness(const AvrHarness&) = delete;
  AvrHarness& operator=(const AvrHarness&) = delete;

  /// Loads the ELF and wires everything; false (with a message on stderr) on failure.
  bool load();
  /// Runs until the time limit, the marker line, a crash or the firmware stopping.
  RunResult run();

  /// Byte address of a function in the ELF, by mangled name, demangled name, or demangled name
  /// without its parameter list ("loop", "Foo::update"), or a glob on the demangled name
  /// ("encoderless::Robot<*>::update(*"); -1 if none.
  long symbolAddress(const std::string& name) const;
  avr_t* avr() { return avr_; }
  static const uint8_t kStackPaint = 0xC5;

  // simavr callbacks (public so the C trampolines can reach them)
  void onUartByte(uint8_t b);
  void onAdcTrigger(uint32_t muxValue);
  void onPinEdge(uint8_t arduinoPin, uint32_t level);
  void onTwi(uint32_t msgValue);
  uint64_t onTick(uint64_t when);
  void driveInputs(bool force);

 private:
  struct PinWatch;
  struct SymbolWatch {
    std::string name;
    uint32_t addr = 0;
    bool inside = false;
    uint16_t entrySp = 0;
    uint64_t entryCycle = 0, entryTwi = 0, entryMissing = 0;
  };
  void checkSymbols();
  void buildPcProfile();
  void flushPcPending(bool step);
  std::vector<uint64_t> pcCycles_;  // by word address
  std::vector<uint64_t> pcStepCycles_;  // by word address, intervals marked by the step pin
  std::vector<std::pair<uint32_t, uint32_t>> pcPending_, pcCurrent_;  // (word, cycles) not yet classified
  uint64_t lastPcCycle_ = 0;
  uint32_t lastPc_ = 0;
  int profileHigh_ = 0;             // profile pins currently high
  uint64_t stepEntries_ = 0;        // times stepSymbol was entered
  std::vector<SymbolWatch> symbolWatches_;
  void advanceWorld();
  uint64_t usNow() const;
  void saveEeprom();
  uint64_t twiBusyNow() const;

  sim::Board& board_;
  HarnessOptions opt_;
  avr_t* avr_ = nullptr;
  avr_irq_t* twiIrqs_ = nullptr;
  std::vector<PinWatch*> watches_;
  std::map<long, std::string> symbols_;
  std::vector<std::pair<std::string, long>> symbolList_;
  RunResult res_;
  std::string line_;
  bool markerSeen_ = false;
  uint64_t lastAdvanceUs_ = 0;
  // TWI slave state
  encoderless::fakes::I2cDeviceModel* twiDev_ = nullptr;
  bool twiRead_ = false;
  bool twiFirstWrite_ = false;
  bool twiActive_ = false;
  uint64_t twiStartCycle_ = 0;
  // inputs
  std::map<uint8_t, int> inputLevels_;
  struct ExternalPull {
    uint8_t mask = 0, value = 0;
  };
  std::map<char, ExternalPull> externalPulls_;
  size_t sendPos_ = 0;
  uint64_t nextSendUs_ = 0;
};

}  // namespace firmware

#endif  // ENCODERLESS_FIRMWARE_AVR_HARNESS_H
