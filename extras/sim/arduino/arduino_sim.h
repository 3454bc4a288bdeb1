// Control side of the native Arduino runtime: which sim::Board the Arduino API talks to, the cost
// model that makes simulated time pass, and the runner that calls a sketch's setup() and loop()
// until a simulated-time limit or a stop condition. Host-only, C++17.
//
//   sim::Board& board = ...;             // the virtual robot (sim::RobotBoard) or a test board
//   arduino_sim::RunOptions opt;
//   opt.seconds = 60;                    // simulated seconds
//   arduino_sim::RunResult r = arduino_sim::run(board, setup, loop, opt);
//
// Everything that takes time in the Arduino API goes through spend(), which moves the board
// with Board::advanceTo(); spend() is also where a run is stopped (time limit, stop request),
// by throwing StopSketch, which unwinds out of setup()/loop() wherever the sketch is waiting.
#ifndef ARDUINO_SIM_ARDUINO_SIM_H
#define ARDUINO_SIM_ARDUINO_SIM_H

#include <stdint.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "../board.h"

namespace arduino_sim {

/// Simulated cost of each Arduino call (µs unless said). Defaults are figures for a 16 MHz AVR.
struct Costs {
  uint32_t clockReadUs = 4;      ///< micros() / millis(): about 4 µs of interrupt-locked code on AVR
  uint32_t microsResolutionUs = 4;  ///< micros() returns multiples of this (4 µs at 16 MHz)
  uint32_t digitalIoUs = 4;      ///< pinMode / digitalRead / digitalWrite (~3.5 µs on AVR)
  uint32_t analogReadUs = 112;   ///< 13 ADC clocks at 125 kHz plus set-up
  uint32_t loopCallUs = 1;       ///< the core's main() between two loop() calls
  uint32_t serialCallUs = 1;     ///< Serial.available() / read() / peek()
  uint32_t i2cByteExtraNs = 2500;  ///< per I2C byte on top of 9 bit times (TWI interrupt work)
  uint32_t eepromWriteUs = 3400; ///< one EEPROM byte programmed
  bool serialTiming = true;      ///< Serial output drains at the baud rate (false: free)

  // ---- the sketch's own computation (the compute model) ----
  // The host runs the sketch's code in no simulated time; a 16 MHz AVR needs about a millisecond
  // for a control step, so there its commands leave later after the gyro data than here. The
  // compute model charges that work, deterministically (never from a wall clock), per unit of work
  // the sketch does, each at the Arduino call that comes with it: a poll (a clock read), a register
  // read, a FIFO read (its samples' yaw work), an IR reading, a control step (its first servo
  // command, written or not), each further servo command of the step, each Servo write. The
  // amounts are measured on the AVR build: SelfCalibrate in the firmware harness (extras/firmware,
  // Mega, simavr cycle counts) with Mpu6050::update, SharpIr::update, Mixer::drive,
  // Servo::writeMicroseconds and micros timed from entry to return (--profile-symbol).
  // `extras/sim/arduino/measure-compute` measures every one of them again (the AVR code gets
  // faster; update the figures below with what it prints).
  // Measured on the library of commit c2f5439 (Mega, SelfCalibrate, seed 1, medians). Since the
  // driver's SampleClock (890dde1) a sample's update reads the count and the FIFO in one call and
  // an empty count read is rare (239 of 6,149 reads): the register-read figure is such a count-only
  // update (78.8 us), the FIFO figure a data update (198.3 us) less two of them (measure-compute
  // still takes the most common bus time for a count read, now the data update's two transfers, so
  // its read and FIFO lines misread: these two are from its timeline.txt). At 159d86a the
  // poll, read, FIFO, step, command and side figures were 11, 71, 42, 375, 685, 45 us; at fc21a03
  // the FIFO, step, command and side figures were 112, 391, 412, 51 µs (the FIFO read's yaw work
  // is one multiply now; the staircase's steps do their window arithmetic at the command); on 528e9ed
  // the read, FIFO, IR, step, command and side figures were 74, 106, 146, 416, 386, 52 µs, at
  // 906dfeb the read, step, command, side and call figures 74, 426, 392, 51, 3 µs, at 164677e,
  // before the AVR speed-ups, 104, 1052, 524, 142, 43 µs (the poll, FIFO and IR work was not
  // charged then).
  /// On unless the environment has EL_SIM_COMPUTE=0 when the Costs are made (run() with
  /// keepCosts = false, or the first use of the runtime): false = computation takes no time.
  bool compute = computeModelDefault();
  /// Per Wire.requestFrom(): the driver's work around a register read (an Mpu6050::update()
  /// that reads the FIFO count and finds no data, less its I2C bus time).
  uint32_t computeI2cReadUs = 79;
  /// On top, per Wire.requestFrom() of kFifoRegister (a FIFO data read): the yaw integration and
  /// zero-rate work of the samples it brings (an Mpu6050::update() that reads the count and one
  /// transfer of samples, less its bus time and two computeI2cReadUs).
  uint32_t computeFifoReadUs = 41;
  /// The register a FIFO data read starts at (the MPU6050's FIFO_R_W): the one register the
  /// compute model knows, since a FIFO read brings work no other read does.
  static constexpr uint8_t kFifoRegister = 0x74;
  /// Per analogRead(), after the conversion: the IR code around a reading (a SharpIr::update()
  /// that reads, less analogReadUs). The library reads analog inputs for the Sharp ranger only.
  uint32_t computeAnalogReadUs = 145;
  /// Per micros() call, before the clock is read: the library's polling between two clock reads
  /// (a sketch loop that finds nothing due: Mpu6050::update() skipping the bus, SharpIr::update()
  /// without a reading, the control loops' time checks). The AVR's poll loop period, shared among
  /// its micros() calls, less clockReadUs. Without it the native loop polls every 8 µs instead of
  /// 30, its 5 ms control steps hardly drift against the gyro's samples and the servos' frames,
  /// and the relay tuner falls into oscillations locked to the frames (Tu 0.120 s, Ku up to 30 %
  /// high on a third of the seeds).
  uint32_t computePollUs = 14;
  /// Before the first servo command of a step (a ServoPin write, sent or skipped as a repeat:
  /// Servo::writeMicroseconds or Servo::repeatMicroseconds, not right after another one) while a
  /// control loop runs, i.e. the previous step's commands are at most controlLoopGapUs old: the
  /// control law, mixing and servo map after the sensor reads (end of the last Mpu6050::update()
  /// or SharpIr::update() to the first servo write, in steps that write both servos).
  uint32_t computeControlStepUs = 372;
  /// The same for a command after a pause (no commands for more than controlLoopGapUs: an
  /// open-loop pulse step, a stop): the dead-zone step B's pulse steps.
  uint32_t computeCommandUs = 686;
  /// A closed loop commands every control period (SelfCalibration 5 ms, the planner 10 ms); the
  /// open-loop sweeps change a pulse every 60 ms or more.
  uint32_t controlLoopGapUs = 25000;
  /// Before each further servo command of the same step: the other side's mixing and servo map
  /// (start-to-start spacing of the writes of a step that writes both, minus one write call).
  uint32_t computeServoSideUs = 46;
  /// Each Servo::writeMicroseconds() call itself (the project's AVR Servo library: ~50 cycles
  /// since its microseconds-to-ticks conversion is a multiply; 680 with the 32-bit divide). A
  /// repeat costs nothing of it: ServoPin does not call the library.
  uint32_t computeServoCallUs = 3;

  // ---- when a servo acts on a written width ----
  /// On unless EL_SIM_SERVO_PULSE=0: Servo makes the AVR Servo library's pulse train
  /// (extras/libraries/Servo: one timer started at an attach while none is attached, its first
  /// frame 50 µs later (plus Board::servoFramePhaseUs()), frames every 20 ms, the channels that
  /// were attached in this run one after the other in the order the Servo objects were made, a
  /// detached one keeping its slot), each pulse with the width its channel had at its rise, and
  /// hands each to the board when it ends (Board::servoPulse), as the firmware harness does; a
  /// detach cuts a pulse that is rising and the servo stops 22 ms after its last rise (its next
  /// pulse missing, the harness's rule). Off: widths and stops reach the board at once
  /// (Board::servoWrite / servoStop, the servo model's own frames).
  bool servoPulse = switchFromEnvironment("EL_SIM_SERVO_PULSE");

  static bool computeModelDefault() { return switchFromEnvironment("EL_SIM_COMPUTE"); }
  /// A model switch from the environment: unset or empty -> on; "0", "off", "false", "no" -> off.
  static bool switchFromEnvironment(const char* name);
};

/// Thrown by spend() to end a run (time limit reached or stop requested). Not an error.
struct StopSketch {
  std::string reason;
};

/// Thrown when the sketch would hang forever on real hardware (e.g. a stuck I2C bus with no
/// Wire timeout). The run ends with RunResult::halted set and the reason.
struct SketchHalted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Attach the runtime to a board and reset its state (pins, Serial, Wire, random seed, costs are
/// kept). run() does this itself.
void begin(sim::Board& board);
/// Detach (the Arduino API then has no board; any call that needs one throws std::logic_error).
void end();
bool attached();
sim::Board& board();
Costs& costs();

/// Let `us` microseconds of simulated time pass (through Board::advanceTo). Throws StopSketch when
/// the run's time limit is reached or a stop was requested.
void spend(uint64_t us);
/// Advance to an absolute simulated time (no-op if already past).
void spendUntil(uint64_t simUs);
/// Simulated time now, µs since power-up (64-bit, never wraps).
uint64_t nowUs();
/// Added to the simulated time for micros()/millis() only, so a sketch can be run close to the
/// uint32_t wrap of micros() (e.g. 0xFFFFFFFF - 5e6 wraps 5 s into the run).
void setMicrosOffset(uint32_t offsetUs);

/// Ask the current run to end at the sketch's next time-consuming call.
void requestStop(const std::string& reason);
bool stopRequested();

/// Everything the sketch printed since the run started (also sent to Board::serialWrite).
const std::string& serialOutput();

/// Counts calls of spend() (atomically): a watchdog in another thread sees from it whether the
/// sketch still calls into the Arduino API, i.e. whether simulated time can still pass.
uint64_t progressCount();

struct RunOptions {
  double seconds = 10.0;        ///< simulated-time limit (from the start of the run)
  uint64_t maxLoops = 0;        ///< stop after this many loop() calls (0 = no limit)
  std::string untilOutput;      ///< stop once the sketch has printed this text ("" = never)
  std::function<bool()> stopWhen;   ///< checked after every loop() and at every spend()
  std::function<void()> afterLoop;  ///< called after every loop() (e.g. to sample the world)
  bool keepCosts = true;        ///< false: reset costs() to the defaults
};

struct RunResult {
  uint64_t loops = 0;           ///< completed loop() calls
  uint64_t simUs = 0;           ///< simulated time at the end
  bool timeLimit = false;       ///< ended by the seconds limit
  bool halted = false;          ///< ended by SketchHalted (the sketch would hang on hardware)
  std::string reason;           ///< why it ended
};

/// Runs setup() then loop() repeatedly on the board until a limit or stop condition. Never sleeps.
RunResult run(sim::Board& board, void (*setupFn)(), void (*loopFn)(), const RunOptions& options);

}  // namespace arduino_sim

#endif  // ARDUINO_SIM_ARDUINO_SIM_H
