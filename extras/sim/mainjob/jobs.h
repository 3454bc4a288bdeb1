// The main job's programs: each links one sketch (SelfCalibrate, IrSensorFit or the original
// open-loop controller) with the native Arduino runtime and the virtual robot, and runs one job.
#ifndef ENCODERLESS_SIM_MAINJOB_JOBS_H
#define ENCODERLESS_SIM_MAINJOB_JOBS_H

#include <stdint.h>

#include <string>
#include <utility>
#include <vector>

namespace mainjob {

struct JobOptions {
  std::string robotFile;
  std::string outDir = "build/sim";
  std::string eepromFile;      ///< loaded before the run (IrSensorFit's result), saved after
  uint32_t seed = 1;
  double startCm = 20;         ///< wall distance in front of the IR sensor at the start
  double startAngleDeg = 0;    ///< the robot's angle to the wall's normal at the start
  bool calibrateOnly = false;
  bool echo = false;           ///< copy the sketch's Serial output to stdout
  int driftCycles = 22;        ///< line back and forth: 50 cm + 180 deg each, ~14 s at 5 cm/s
  double wallBounceS = 300;
  int population = 0;          ///< > 0: calibrate this many randomised robots
  int jobs = 2;                ///< robots calibrated at once (processes)
  int member = -1;
  std::string tableFile;       ///< --table: print the metric table of this summary.csv and stop
  bool thesisMode = false;     ///< the linked SelfCalibrate was built with SELFCALIBRATE_THESIS=1             ///< >= 0: run only this robot of the population, showing its Serial
};

/// metric,value rows in order.
class Summary {
 public:
  void add(const std::string& metric, double value) { rows_.push_back({metric, value}); }
  double get(const std::string& metric, double missing) const;
  bool write(const std::string& file) const;
  /// Rows from a file write() made (appended); false if it cannot be read.
  bool read(const std::string& file);
  const std::vector<std::pair<std::string, double>>& rows() const { return rows_; }

 private:
  std::vector<std::pair<std::string, double>> rows_;
};

/// The table of the thesis's metrics: ours, the target, the thesis's figure.
void printTable(const Summary& s, const char* mode);

int selfCalibrationJob(const JobOptions& o);
/// Prints the table of o.tableFile (a summary.csv, e.g. the medians over seeds extras/sim/run writes).
int tableJob(const JobOptions& o);
int populationJob(const JobOptions& o);
int irFitJob(const JobOptions& o);
int openLoopJob(const JobOptions& o);

/// Parses the common command line; exits on --help or an error.
JobOptions parseJobOptions(int argc, char** argv, const char* usage);

}  // namespace mainjob

#endif  // ENCODERLESS_SIM_MAINJOB_JOBS_H
