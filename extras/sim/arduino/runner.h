// The command line shared by the sketch runners (run_bare_main.cpp, run_robot_main.cpp): run the
// sketch linked into the program (its global setup() and loop()) on a board for a simulated time,
// then report how the run ended and how fast it went.
#ifndef ARDUINO_SIM_RUNNER_H
#define ARDUINO_SIM_RUNNER_H

#include <stdio.h>
#include <stdlib.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "arduino_sim.h"

void setup();
void loop();

namespace arduino_sim {

struct CommonOptions {
  double seconds = 10;
  uint64_t maxLoops = 0;
  std::string until, input, eepromFile;
  uint32_t microsOffset = 0;
  bool quiet = false;
  double stallSeconds = 3;  // wall seconds without any Arduino call before giving up
};

inline const char* commonUsage() {
  return "  --seconds S        simulated seconds to run (default 10)\n"
         "  --until TEXT       stop once the sketch has printed TEXT\n"
         "  --max-loops N      stop after N loop() calls\n"
         "  --input TEXT       bytes the sketch reads from Serial (\\n for a newline)\n"
         "  --eeprom FILE      EEPROM contents: loaded before (if the file exists), saved after\n"
         "  --micros-offset N  start micros() at N (e.g. 4289967296 wraps it 5 s into the run)\n"
         "  --quiet            do not echo the sketch's Serial output\n"
         "  --stall S          give up when the sketch calls nothing of the Arduino API for S wall\n"
         "                     seconds (e.g. while (true) {} after an error; default 3)\n";
}

inline std::string unescape(const std::string& s) {
  std::string r;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      const char c = s[++i];
      r += c == 'n' ? '\n' : c == 'r' ? '\r' : c == 't' ? '\t' : c;
    } else {
      r += s[i];
    }
  }
  return r;
}

/// Consumes argv[i] (and its value) if it is a common option; false if it is not one.
inline bool parseCommon(int& i, int argc, char** argv, CommonOptions& o) {
  const std::string a = argv[i];
  auto value = [&]() -> std::string {
    if (i + 1 >= argc) {
      fprintf(stderr, "%s needs a value\n", a.c_str());
      exit(64);
    }
    return argv[++i];
  };
  if (a == "--seconds") o.seconds = atof(value().c_str());
  else if (a == "--until") o.until = unescape(value());
  else if (a == "--max-loops") o.maxLoops = strtoull(value().c_str(), nullptr, 10);
  else if (a == "--input") o.input = unescape(value());
  else if (a == "--eeprom") o.eepromFile = value();
  else if (a == "--micros-offset") o.microsOffset = uint32_t(strtoul(value().c_str(), nullptr, 0));
  else if (a == "--quiet") o.quiet = true;
  else if (a == "--stall") o.stallSeconds = atof(value().c_str());
  else return false;
  return true;
}

/// Runs the linked sketch on `board` (a BareBoard or sim::RobotBoard: anything with
/// addSerialInput, loadEeprom and saveEeprom). Exit code: 0; 3 when the sketch would hang on a
/// stuck bus; 4 when it stalled (see --stall).
template <typename BoardT>
int runAndReport(BoardT& board, const CommonOptions& o, const char* label) {
  if (!o.eepromFile.empty()) board.loadEeprom(o.eepromFile);
  if (!o.input.empty()) board.addSerialInput(o.input);
  RunOptions ro;
  ro.seconds = o.seconds;
  ro.maxLoops = o.maxLoops;
  ro.untilOutput = o.until;
  setMicrosOffset(o.microsOffset);
  // A sketch spinning in a loop that calls nothing (while (true) {} after "no gyro") would hang
  // the host as it hangs the board, with no simulated time passing: a watchdog thread ends it.
  std::atomic<bool> done{false};
  std::thread watchdog([&] {
    uint64_t last = progressCount();
    auto since = std::chrono::steady_clock::now();
    while (!done.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const uint64_t p = progressCount();
      const auto now = std::chrono::steady_clock::now();
      if (p != last) {
        last = p;
        since = now;
      } else if (std::chrono::duration<double>(now - since).count() > o.stallSeconds) {
        fflush(stdout);
        fprintf(stderr,
                "\n%s: STALLED at %.3f s simulated: for %.1f s of wall time the sketch called nothing of the "
                "Arduino API, so no simulated time passed (a loop like while (true) {}: the board hangs there too)\n",
                label, double(board.nowUs()) * 1e-6, o.stallSeconds);
        fflush(stderr);
        _exit(4);
      }
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = run(board, setup, loop, ro);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  done = true;
  watchdog.join();
  if (!o.eepromFile.empty() && !board.saveEeprom(o.eepromFile))
    fprintf(stderr, "%s: could not save EEPROM to %s\n", label, o.eepromFile.c_str());
  fflush(stdout);
  const double simS = double(r.simUs) * 1e-6;
  fprintf(stderr, "\n%s: %s after %.3f s simulated, %llu loop() calls, %.3f s wall (%.0fx real time)\n", label,
          r.halted ? "HALTED" : "ended", simS, (unsigned long long)r.loops, wall, wall > 0 ? simS / wall : 0.0);
  fprintf(stderr, "%s: reason: %s\n", label, r.reason.c_str());
  return r.halted ? 3 : 0;
}

}  // namespace arduino_sim

#endif  // ARDUINO_SIM_RUNNER_H
