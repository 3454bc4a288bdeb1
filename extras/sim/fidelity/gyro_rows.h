// Fidelity rows for the MPU6050 model's DMP stand-in: the real robots' static-drift logs
// (extras/data/gnbot/gyro_static_drift_{1,2,3}.csv: yaw from the MotionApps 2.0 DMP of a GNBot at
// rest after power-up) against the model run the same way. Three rows per log: the drift-rate
// magnitude in the start-up transient (5-17 s), the end of the transient (first time the rate over
// 0.5 s falls below 1 deg/s) and the settled drift from 23 s to the end of the log (deg/min, CCW
// positive). Simulated values are the mean over 32 seeds (one seed's settled drift over a 70 s log
// scatters by about 0.05 deg/min, from the gyro's white noise); tolerance 25 % of the measured value.
// Provenance: partly circular. Mpu6050Params' DMP defaults were fitted to the mean over these three
// logs (initial error 3.4 deg/s, settled 0.33 deg/min); each row checks that the model is within 25 %
// of one robot. The sign of the initial error differs between robots (file 1 drifts the other way),
// so the transient is compared as a magnitude. Host-only (C++17).
#ifndef ENCODERLESS_SIM_FIDELITY_GYRO_ROWS_H
#define ENCODERLESS_SIM_FIDELITY_GYRO_ROWS_H

#include <string>
#include <vector>

#include "fidelity/fidelity_row.h"

namespace sim {

/// dataDir: extras/data/gnbot. If outDir is not empty, writes gyro_static_drift_<n>.svg there (yaw
/// against time, real and simulated) and appends the file names to *plots (if given).
FidelityRows gyroFidelityRows(const std::string& dataDir, const std::string& outDir = "",
                              std::vector<std::string>* plots = nullptr);

}  // namespace sim

#endif  // ENCODERLESS_SIM_FIDELITY_GYRO_ROWS_H
