#include "jobs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "recorder.h"

#ifndef EL_SIM_DIR
#define EL_SIM_DIR "extras/sim"
#endif

namespace mainjob {

double Summary::get(const std::string& metric, double missing) const {
  for (const auto& r : rows_)
    if (r.first == metric) return r.second;
  return missing;
}

bool Summary::write(const std::string& file) const {
  FILE* f = fopen(file.c_str(), "w");
  if (!f) return false;
  fprintf(f, "metric,value\n");
  for (const auto& r : rows_) fprintf(f, "%s,%.4g\n", r.first.c_str(), r.second);
  return fclose(f) == 0;
}

bool Summary::read(const std::string& file) {
  FILE* f = fopen(file.c_str(), "r");
  if (!f) return false;
  char line[256];
  while (fgets(line, sizeof line, f)) {
    char* comma = strchr(line, ',');
    if (!comma || strncmp(line, "metric,", 7) == 0) continue;
    *comma = 0;
    add(line, strtod(comma + 1, nullptr));
  }
  return fclose(f) == 0;
}

int tableJob(const JobOptions& o) {
  Summary s;
  if (!s.read(o.tableFile)) {
    fprintf(stderr, "main_job: cannot read %s\n", o.tableFile.c_str());
    return 1;
  }
  printTable(s, o.thesisMode ? "thesis, median over seeds" : "default, median over seeds");
  return 0;
}

void printTable(const Summary& s, const char* mode) {
  struct Row {
    const char* metric;
    const char* what;
    double target, thesis;
  };
  const Row rows[] = {
      {"calibration_time_s", "self-calibration time (s)", 45, 92},
      {"square_drift_cm_per_m", "40 cm square, closure (cm per m of side)", 1.5, 3},
      {"square_drift_cm_per_m_worst_size", "squares 10-40 cm, worst closure (cm/m)", 1.5, 3},
      {"circle_error_cm_per_m", "circles 10-40 cm, diameter error (cm/m)", 4, 8},
      {"line_drift_cm_per_m_2_6", "1 m lines at 2-6 cm/s, end error (cm/m)", 3, 6},
      {"line_drift_cm_per_m_6_10", "1 m lines at 6-10 cm/s, end error (cm/m)", 5, 9},
      {"square_drift_cm_per_m_2_6", "30 cm squares at 2-6 cm/s, closure (cm/m)", 3, 6},
      {"square_drift_cm_per_m_6_10", "30 cm squares at 6-10 cm/s, closure (cm/m)", 5, 9},
      {"yaw_drift_deg_per_min", "yaw drift while moving (deg/min)", 1, 2},
  };
  printf("\n%-48s %10s %8s %8s  %s\n", "metric (mode: ", "this run", "target", "thesis", "");
  printf("%-48s\n", (std::string("  ") + mode + ")").c_str());
  for (const Row& r : rows) {
    const double v = s.get(r.metric, NAN);
    const char* mark = isnan(v) ? "n/a" : (v <= r.target ? "ok" : "MISSED");
    printf("%-48s %10.2f %8.1f %8.1f  %s\n", r.what, v, r.target, r.thesis, mark);
  }
  const double ok = s.get("calibration_ok", 0);
  printf("%-48s %10s\n", "calibration", ok > 0 ? "ok" : "FAILED");
  const double turn = s.get("turn_error_deg_per_180", NAN);
  if (!isnan(turn))
    printf("%-48s %10.2f  (the gyro-scale error a turn adds; the alternating turns cancel it)\n",
           "180 deg turns of that line, heading error (deg)", turn);
  const double wb = s.get("wallbounce_leg_bend_cm_per_m", NAN), owb = s.get("openloop_wallbounce_leg_bend_cm_per_m", NAN);
  if (!isnan(wb))
    printf("%-48s %10.2f  (original open-loop controller: %.2f)\n", "wall-bounce legs, bend (cm per m of leg)", wb, owb);
  const double cov = s.get("wallbounce_coverage", NAN), ocov = s.get("openloop_wallbounce_coverage", NAN);
  if (!isnan(cov))
    printf("%-48s %9.0f%%  (original open-loop controller: %.0f%%)\n", "wall-bounce arena coverage in 5 min", 100 * cov,
           100 * ocov);
}

JobOptions parseJobOptions(int argc, char** argv, const char* usage) {
  JobOptions o;
  o.robotFile = std::string(EL_SIM_DIR) + "/robots/gnbot.robot";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        fprintf(stderr, "%s needs a value\n", a.c_str());
        exit(64);
      }
      return argv[++i];
    };
    if (a == "--robot") o.robotFile = value();
    else if (a == "--out") o.outDir = value();
    else if (a == "--eeprom") o.eepromFile = value();
    else if (a == "--seed") o.seed = uint32_t(strtoul(value().c_str(), nullptr, 10));
    else if (a == "--start-cm") o.startCm = atof(value().c_str());
    else if (a == "--start-angle") o.startAngleDeg = atof(value().c_str());
    else if (a == "--calibrate-only") o.calibrateOnly = true;
    else if (a == "--echo") o.echo = true;
    else if (a == "--drift-cycles") o.driftCycles = atoi(value().c_str());
    else if (a == "--wall-bounce-s") o.wallBounceS = atof(value().c_str());
    else if (a == "--population") o.population = atoi(value().c_str());
    else if (a == "--jobs") o.jobs = atoi(value().c_str());
    else if (a == "--member") o.member = atoi(value().c_str());
    else if (a == "--table") o.tableFile = value();
    else {
      fprintf(stderr, "%s", usage);
      exit(a == "--help" ? 0 : 64);
    }
  }
  sim::makeDirs(o.outDir);
  return o;
}

}  // namespace mainjob
