// main_job: examples/SelfCalibrate on the virtual robot (see selfcal_job.cpp, population.cpp).
#include "jobs.h"

int main(int argc, char** argv) {
  mainjob::JobOptions o = mainjob::parseJobOptions(
      argc, argv,
      "usage: main_job [--robot FILE] [--seed N] [--out DIR] [--eeprom FILE] [--start-cm D] [--start-angle DEG]\n"
      "                [--calibrate-only] [--drift-cycles N] [--wall-bounce-s S] [--population N [--jobs J]] [--echo]\n"
      "       main_job --table SUMMARY.csv   (prints its metric table)\n");
#if defined(SELFCALIBRATE_THESIS) && SELFCALIBRATE_THESIS
  o.thesisMode = true;
#endif
  if (!o.tableFile.empty()) return mainjob::tableJob(o);
  return o.population > 0 ? mainjob::populationJob(o) : mainjob::selfCalibrationJob(o);
}
