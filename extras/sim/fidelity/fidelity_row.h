// One comparison of a simulated experiment against the real GNBot data (extras/data/gnbot).
#ifndef ENCODERLESS_SIM_FIDELITY_ROW_H
#define ENCODERLESS_SIM_FIDELITY_ROW_H

#include <cmath>
#include <string>
#include <vector>

namespace sim {

struct FidelityRow {
  std::string experiment;  // e.g. "pivot sweep, same wheels, left motor"
  std::string quantity;    // e.g. "dead band upper edge"
  std::string unit;        // e.g. "us"
  double simulated = 0;
  double measured = 0;
  double tolerance = 0;    // allowed |simulated - measured|, in unit (relative tolerances converted)
  bool pass() const { return std::fabs(simulated - measured) <= tolerance; }
};

using FidelityRows = std::vector<FidelityRow>;

/// A row from its parts (tolerance absolute, in unit).
inline FidelityRow row(const std::string& experiment, const std::string& quantity, const std::string& unit,
                       double simulated, double measured, double tolerance) {
  FidelityRow r;
  r.experiment = experiment;
  r.quantity = quantity;
  r.unit = unit;
  r.simulated = simulated;
  r.measured = measured;
  r.tolerance = tolerance;
  return r;
}

}  // namespace sim

#endif  // ENCODERLESS_SIM_FIDELITY_ROW_H
