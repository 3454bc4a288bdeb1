// The fidelity check's rows: each simulated experiment against the real GNBot log it mirrors,
// grouped by comparison, with a note saying how independent the comparison is (a row is
// "circular" when the model was built from the very file it is compared with). Also writes the
// SVG plots of simulated against real curves. Host-only (C++17).
#ifndef ENCODERLESS_SIM_FIDELITY_ROWS_H
#define ENCODERLESS_SIM_FIDELITY_ROWS_H

#include <stdint.h>

#include <string>
#include <vector>

#include "fidelity/fidelity_row.h"

namespace sim {

struct RowGroup {
  std::string title;       // e.g. "pivot sweep: gnbot vs motor_sweep_same_wheels.csv"
  std::string provenance;  // "circular: ...", "partly circular: ...", "held out: ..."
  FidelityRows rows;
  bool counted = true;     // false: shown for information, not part of the verdict
  bool pending = false;    // the experiment could not run yet (rows empty)
  std::vector<std::string> plots;  // SVG files written
};

struct FidelityOptions {
  std::string dataDir;    // extras/data/gnbot
  std::string robotsDir;  // extras/sim/robots
  std::string outDir;     // where the SVG plots go ("" = none)
  uint32_t seed = 1;
};

std::vector<RowGroup> pivotSweepGroups(const FidelityOptions& o);
std::vector<RowGroup> irGroups(const FidelityOptions& o);
std::vector<RowGroup> straightSpeedGroups(const FidelityOptions& o);
/// The DMP static-drift rows (fidelity/gyro_rows.h: gyroFidelityRows) or a pending group if not built in.
std::vector<RowGroup> gyroGroups(const FidelityOptions& o);

}  // namespace sim

#endif  // ENCODERLESS_SIM_FIDELITY_ROWS_H
