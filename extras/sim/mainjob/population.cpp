// --population N: SelfCalibrate on N randomised robots (dead band, slope +-20 %, wheel diameters
// +-5 %, gyro bias +-20 deg/s, IR K and C +-10 %, start 12-35 cm from the wall at +-15 deg, the
// servos' frame phase), each in its own process (the sketch's globals start fresh), a few at a
// time. Each robot has its own IR fit stored first, as examples/IrSensorFit would leave it (a
// two-point fit at 10 and 40 cm of that robot's sensor). After calibrating, each drives a 30 cm
// square; its closure is the accuracy.
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "encoderless/calib/calibration_record.h"
#include "encoderless/calib/calibration_store.h"
#include "encoderless/sense/sharp_ir_fit.h"
#include "arduino_sim.h"
#include "jobs.h"
#include "metrics.h"
#include "session.h"

namespace mainjob {

namespace {

struct EepromBytes {  // the Storage seam over the board's EEPROM
  uint8_t* p;
  uint16_t n;
  uint16_t size() const { return n; }
  uint8_t read(uint16_t a) const { return p[a]; }
  bool write(uint16_t a, uint8_t v) {
    p[a] = v;
    return true;
  }
};

struct Member {
  sim::RobotConfig cfg;
  double startCm, angleDeg;
};

Member randomise(const sim::RobotConfig& base, uint32_t seed) {
  std::mt19937 rng(seed);
  auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  Member m{base, u(12, 35), u(-15, 15)};
  for (sim::ServoParams* s : {&m.cfg.left, &m.cfg.right}) {
    s->offsetUs += u(-25, 25);
    s->gain *= u(0.8, 1.2);
  }
  m.cfg.leftWheelRadiusCm *= u(0.95, 1.05);
  m.cfg.rightWheelRadiusCm *= u(0.95, 1.05);
  m.cfg.gyro.biasDps[2] = u(-20, 20);
  m.cfg.ir.kVcm *= u(0.9, 1.1);
  m.cfg.ir.cV *= u(0.9, 1.1);
  // The servos' 50 Hz frames start whenever the robot was switched on (one timer pulses both, one
  // after the other: they keep their offset). Drawn last, so the other draws stay what they were.
  // The native runtime's pulse train (Costs::servoPulse) takes the left servo's phase as its
  // frames' offset from the Servo timer's start (Board::servoFramePhaseUs): the phase between
  // the MPU6050's own sample clock and the AVR's timer, which the simulator's clocks would
  // otherwise fix.
  const double phaseMs = u(0, 20);
  for (sim::ServoParams* s : {&m.cfg.left, &m.cfg.right}) s->framePhaseMs = fmod(s->framePhaseMs + phaseMs, s->framePeriodMs);
  m.cfg.seed = seed;
  return m;
}

// One robot, in a child process: prints "RESULT <i> <ok> <calibration s> <closure cm> <reason>".
void runMember(int i, const Member& m, int fd, bool echo = false) {
  Session s(m.cfg, m.cfg.seed);
  s.board().setEchoSerial(echo);
  {  // the robot's own IR fit, stored as IrSensorFit does
    sim::SharpIrModel ir(m.cfg.ir, 1);
    const float v10 = float(ir.curveVolts(10)), v40 = float(ir.curveVolts(40));
    encoderless::SharpIrModel fit;
    encoderless::fitSharpTwoPoint(10, v10, 40, v40, fit);
    encoderless::CalibrationRecord r = encoderless::CalibrationRecord::defaults();
    r.irKVoltCm = fit.kVoltCm();
    r.irCVolt = fit.cVolts();
    r.stepsDone = encoderless::kStepIrFit;
    EepromBytes e{s.board().eeprom(), s.board().eepromSize()};
    encoderless::CalibrationStore<EepromBytes> store(e);
    store.save(r);
  }
  s.wallAhead(m.startCm);
  sim::Pose p = s.world().pose();
  p.headingRad = m.angleDeg * M_PI / 180.0;
  s.world().setPose(p);
  int outcome = -1;
  std::string reason = "timeout";
  double calS = NAN;
  s.add(s.waitForAny({"calibration saved", "calibration failed", "gyro:"}, &outcome, 300));
  s.add(s.act([&](Session& ss) {
    reason = ss.lastLine();
    if (outcome != 0) arduino_sim::requestStop("calibration failed");
  }));
  s.add(s.waitFor("calibration: ", 30));
  s.add(s.act([&](Session& ss) {
    const char* q = strstr(ss.lastLine().c_str(), "calibration: ");
    if (q) calS = atof(q + strlen("calibration: "));
  }));
  s.add(s.waitFor("ready:", 30));
  s.add(s.act([](Session& ss) {
    ss.world().clearWalls();
    ss.placeAt(0, 0);
    ss.startRecording("square");
  }));
  s.add(s.send("s 30"));
  s.add(s.waitFor("done:", 200));
  s.add(s.pause(0.5));
  const bool finished = s.run(500);
  const double closure = finished ? closureCm(s.path("square")) : NAN;
  for (char& c : reason)
    if (c == '\n' || c == '\r') c = ' ';
  char line[512];
  snprintf(line, sizeof line, "RESULT %d %d %.2f %.3f %s\n", i, outcome == 0 && finished ? 1 : 0, calS, closure,
           outcome == 0 ? (finished ? "ok" : s.why().c_str()) : reason.c_str());
  if (write(fd, line, strlen(line)) < 0) _exit(2);
}

}  // namespace

int populationJob(const JobOptions& o) {
  const sim::RobotConfig base = sim::loadRobotFile(o.robotFile);
  const int n = o.population;
  if (o.member >= 0) {  // one robot of the population, in this process, its Serial shown
    const Member m = randomise(base, o.seed * 1000003u + uint32_t(o.member));
    runMember(o.member, m, 1, true);
    return 0;
  }
  std::vector<std::string> results(n);
  int next = 0, running = 0, done = 0;
  std::map<pid_t, std::pair<int, int>> kids;  // pid -> (member, read fd)
  while (done < n) {
    while (running < std::max(1, o.jobs) && next < n) {
      int fds[2];
      if (pipe(fds) != 0) return 2;
      const Member m = randomise(base, o.seed * 1000003u + uint32_t(next));
      fflush(nullptr);
      const pid_t pid = fork();
      if (pid == 0) {
        close(fds[0]);
        runMember(next, m, fds[1]);
        _exit(0);
      }
      close(fds[1]);
      kids[pid] = {next, fds[0]};
      ++next;
      ++running;
    }
    int status = 0;
    const pid_t pid = wait(&status);
    if (pid <= 0) break;
    auto it = kids.find(pid);
    if (it == kids.end()) continue;
    char buf[1024];
    const ssize_t k = read(it->second.second, buf, sizeof buf - 1);
    close(it->second.second);
    buf[k > 0 ? k : 0] = 0;
    results[it->second.first] = k > 0 ? buf : "RESULT " + std::to_string(it->second.first) + " 0 nan nan crashed\n";
    kids.erase(it);
    --running;
    ++done;
    if (done % 20 == 0 || done == n) fprintf(stderr, "[population] %d of %d robots done\n", done, n);
  }
  // summary
  int ok = 0;
  std::vector<double> cal, clo;
  std::map<std::string, int> reasons;
  FILE* f = fopen((o.outDir + "/population.csv").c_str(), "w");
  if (f) fprintf(f, "robot,ok,calibration_s,square_closure_cm,reason\n");
  for (const std::string& r : results) {
    int i = 0, good = 0;
    double c = NAN, cl = NAN;
    char why[400] = "";
    sscanf(r.c_str(), "RESULT %d %d %lf %lf %399[^\n]", &i, &good, &c, &cl, why);
    if (f) fprintf(f, "%d,%d,%.2f,%.3f,\"%s\"\n", i, good, c, cl, why);
    if (good) {
      ++ok;
      cal.push_back(c);
      clo.push_back(cl);
    } else {
      reasons[why]++;
    }
  }
  if (f) fclose(f);
  auto pct = [](std::vector<double> v, double q) -> double {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(q * (v.size() - 1) + 0.5))];
  };
  printf("\npopulation: %d of %d robots calibrated (%.1f %%)\n", ok, n, 100.0 * ok / std::max(1, n));
  printf("calibration time (s):       median %.1f, 90th %.1f, max %.1f\n", pct(cal, 0.5), pct(cal, 0.9), pct(cal, 1.0));
  printf("30 cm square closure (cm):  median %.2f, 90th %.2f, max %.2f\n", pct(clo, 0.5), pct(clo, 0.9), pct(clo, 1.0));
  for (const auto& kv : reasons) printf("failed (%d): %s\n", kv.second, kv.first.c_str());
  Summary s;
  s.add("population", n);
  s.add("population_success_rate", double(ok) / std::max(1, n));
  s.add("population_calibration_s_median", pct(cal, 0.5));
  s.add("population_square_closure_cm_median", pct(clo, 0.5));
  s.add("population_square_closure_cm_p90", pct(clo, 0.9));
  s.write(o.outDir + "/population_summary.csv");
  return ok * 100 >= 99 * n ? 0 : 1;
}

}  // namespace mainjob
