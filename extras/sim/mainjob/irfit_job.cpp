// examples/IrSensorFit, unchanged, with a scripted operator: at each "Place the lens N cm from the
// wall" the robot is put N cm from a wall and Enter is pressed; at the end the fit is stored (y).
// The EEPROM (the stored fit) is saved to --eeprom for the self-calibration run.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jobs.h"
#include "session.h"

namespace mainjob {

int irFitJob(const JobOptions& o) {
  const sim::RobotConfig cfg = sim::loadRobotFile(o.robotFile);
  Session s(cfg, o.seed);
  s.board().setEchoSerial(o.echo);
  if (!o.eepromFile.empty()) s.board().loadEeprom(o.eepromFile);
  int which = -1;
  std::string fitLine;
  // One operator step: answer every prompt until the sketch asks whether to store the fit.
  const Session::Step prompt = s.waitForAny({"Place the lens ", "Type y"}, &which, 300);
  s.add([&which, prompt](Session& ss) {
    if (!prompt(ss)) return false;
    if (which == 1) {  // the fit is printed: store it
      ss.board().addSerialInput("y\n");
      return true;
    }
    const char* p = strstr(ss.lastLine().c_str(), "Place the lens ");
    const double cm = p ? atof(p + strlen("Place the lens ")) : 20;
    ss.world().clearWalls();
    ss.placeAt(0, 0);
    ss.wallAhead(cm);
    ss.board().addSerialInput("\n");
    return false;  // keep answering
  });
  s.add(s.waitFor("store:", 60));
  s.add(s.act([&fitLine](Session& ss) { fitLine = ss.lastLine(); }));
  const bool ok = s.run(900);
  const std::string& out = s.output();
  const size_t k = out.find("K=");
  if (k != std::string::npos) fprintf(stderr, "[ir fit] %s\n", out.substr(k, out.find('\n', k) - k).c_str());
  fprintf(stderr, "[ir fit] %s\n", fitLine.c_str());
  if (!o.eepromFile.empty()) s.board().saveEeprom(o.eepromFile);
  return ok && fitLine.find("store: ok") != std::string::npos ? 0 : 1;
}

}  // namespace mainjob
