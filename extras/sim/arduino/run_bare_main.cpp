// Runs the linked sketch on a BareBoard (no robot: time, Serial, EEPROM, pins and an empty I2C
// bus). Usage: SKETCH_BINARY [options]; see --help.
#include <stdio.h>
#include <stdlib.h>

#include <string>

#include "bare_board.h"
#include "runner.h"

int main(int argc, char** argv) {
  arduino_sim::CommonOptions o;
  arduino_sim::BareBoard board;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (arduino_sim::parseCommon(i, argc, argv, o)) continue;
    if (a == "--analog" && i + 1 < argc) {  // CH=RAW
      const std::string v = argv[++i];
      const size_t eq = v.find('=');
      if (eq == std::string::npos) return 64;
      board.setAnalog(uint8_t(atoi(v.substr(0, eq).c_str())), uint16_t(atoi(v.substr(eq + 1).c_str())));
    } else if (a == "--digital" && i + 1 < argc) {  // PIN=LEVEL
      const std::string v = argv[++i];
      const size_t eq = v.find('=');
      if (eq == std::string::npos) return 64;
      board.setDigital(uint8_t(atoi(v.substr(0, eq).c_str())), atoi(v.substr(eq + 1).c_str()));
    } else {
      fprintf(stderr,
              "usage: %s [options]\n%s  --analog CH=RAW     analog channel CH reads RAW (0..1023)\n"
              "  --digital PIN=L     digital input PIN reads L (inputs read 1 otherwise)\n",
              argv[0], arduino_sim::commonUsage());
      return a == "--help" ? 0 : 64;
    }
  }
  setvbuf(stdout, nullptr, _IOLBF, 0);
  board.setEcho(!o.quiet);
  return arduino_sim::runAndReport(board, o, "run_sketch(bare)");
}
