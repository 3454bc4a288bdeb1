// Derives the virtual GNBot's model parameters from the real measurements, once, so the robot
// files' numbers can be traced to the data (`fidelity --derive` prints them; a unit test checks
// the robot files still agree). Nothing here is tuned to make a fidelity row pass.
// Host-only (C++17).
#ifndef ENCODERLESS_SIM_FIDELITY_DERIVE_H
#define ENCODERLESS_SIM_FIDELITY_DERIVE_H

#include <string>
#include <vector>

#include "fidelity/experiments.h"

namespace sim {

struct IrDerivation {
  std::string file;
  double kVcm = 0, cV = 0;   // least squares of v = K/d + C over the logged 10..65 cm points
  double peakV = 0, peakCm = 0;  // highest reading below 10 cm and where
  double contactV = 0;       // reading at the smallest logged distance
  double noiseV = 0;         // per-measurement noise: mean (max - min) / 2.85 (8 readings in 300 ms)
  int points = 0;            // how many points the curve was fitted on
};

struct Derivation {
  bool ok = false;
  std::string why;
  // From linear_speed_1.csv and linear_speed_2.csv (robot 2, lab table), commands 0.2..1.0 rad/s:
  // least-squares slopes through the origin of forward and backward speed against the command.
  double tableForwardSlope = 0, tableBackwardSlope = 0;  // cm/s per rad/s
  // The same experiment simulated on gnbot with d = 1 cm and no surface effects (the thesis's
  // motor calibration, then the straight runs): its slopes, in cm/s per rad/s per cm of d. The
  // thesis's linear maps do not give exactly the commanded wheel rate, so speed != d x command.
  double unitForwardSlope = 0, unitBackwardSlope = 0;
  double separationCm = 0;                 // mean of real slope / unit slope over the directions
  double tableForwardFactor = 0, tableBackwardFactor = 0;  // (real / unit slope) / d
  // From linear_speed_3.csv (same robot, foam): (real / unit slope) / d. Modelled as an effect on
  // translation only (surface forward/backward factors): a per-wheel speed factor would slow the
  // pivots too, and the gyro-based motor calibration would then cancel it, while the data show
  // the calibrated robot slower on foam for the same command.
  double foamForwardFactor = 0, foamBackwardFactor = 0;
  ThesisMaps unitMaps;                     // the maps that simulated calibration produced
  // Wheel diameter ratio of the bigger left wheel: motor_sweep_bigger_left_wheel.csv against
  // motor_sweep_same_wheels.csv, left motor, least squares of |rate| ratio outside the dead band.
  double biggerWheelRatio = 0;
  // Parametric servo (tanh knee) fitted to both motors of motor_sweep_same_wheels.csv.
  double deadLowUs = 0, deadHighUs = 0;
  double slopeLow = 0, slopeHigh = 0, satLow = 0, satHigh = 0;  // pivot rad/s (per us)
  // First-order lag of the wheel speed: fitted to the first samples of yaw_step_response_2/3.csv.
  double lagMs = 0;
  std::vector<IrDerivation> ir;  // ir_robot1, ir_robot2, ir_sensor_a, ir_robot2_b

  /// The derived numbers as robot-file lines, with where each came from.
  std::string report() const;
};

/// Reads extras/data/gnbot (dataDir) and derives everything above; the linear-speed numbers also
/// need the gnbot robot file (robotsDir/gnbot.robot) for its servo tables.
Derivation deriveFromData(const std::string& dataDir, const std::string& robotsDir);

}  // namespace sim

#endif  // ENCODERLESS_SIM_FIDELITY_DERIVE_H
