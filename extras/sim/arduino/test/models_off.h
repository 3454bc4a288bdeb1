// Tests that pin the Arduino calls' own costs run without the compute and servo-pulse models
// (compute_model_test.cpp tests those): a ModelsOff in scope switches both off and restores the
// costs when it goes.
#ifndef EL_SIM_ARDUINO_TEST_MODELS_OFF_H
#define EL_SIM_ARDUINO_TEST_MODELS_OFF_H

#include "arduino_sim.h"

struct ModelsOff {
  arduino_sim::Costs saved = arduino_sim::costs();
  ModelsOff() {
    arduino_sim::costs().compute = false;
    arduino_sim::costs().servoPulse = false;
  }
  ~ModelsOff() { arduino_sim::costs() = saved; }
};

#endif  // EL_SIM_ARDUINO_TEST_MODELS_OFF_H
