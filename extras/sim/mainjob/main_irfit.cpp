// irfit_job: examples/IrSensorFit on the virtual robot with a scripted operator (irfit_job.cpp).
#include "jobs.h"

int main(int argc, char** argv) {
  return mainjob::irFitJob(mainjob::parseJobOptions(argc, argv, "usage: irfit_job [--robot FILE] [--seed N] --eeprom FILE [--echo]\n"));
}
