// openloop_job: the original open-loop wall-bounce controller in the arena (openloop_job.cpp).
#include "jobs.h"

int main(int argc, char** argv) {
  return mainjob::openLoopJob(mainjob::parseJobOptions(argc, argv, "usage: openloop_job [--robot FILE] [--seed N] [--out DIR]\n"));
}
