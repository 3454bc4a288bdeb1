// Simulated versions of the real GNBot experiments (extras/data/gnbot), measured the way the real
// ones were, and the loaders and feature extraction that compare them with the data. Rates in
// these functions use the data's convention: DMP yaw rate, CLOCKWISE positive (i2cdevlib's yaw
// grows clockwise; thesis: "alpha positive for clockwise rotations"). Host-only (C++17).
#ifndef ENCODERLESS_SIM_FIDELITY_EXPERIMENTS_H
#define ENCODERLESS_SIM_FIDELITY_EXPERIMENTS_H

#include <stdint.h>

#include <string>
#include <vector>

#include "robot_config.h"
#include "world.h"

namespace sim {

// ---------------------------------------------------------------- pivot sweeps
struct SweepPoint {
  double pulseUs, rateRadS;  // rate: robot yaw rate, clockwise positive (as in the data)
};
using Sweep = std::vector<SweepPoint>;

/// One motor of a real sweep file: motor_sweep_{same_wheels,bigger_left_wheel,tight_wheels}.csv
/// (motor,pulse_us,yaw_rate_rad_s) or the early ones (avgSpeed_L/avgLmotorInput, ...). Empty
/// when the file or the motor's columns are missing.
Sweep loadSweep(const std::string& path, Side motor);

/// The real experiment in simulation: only `motor`'s servo gets pulses (the other is detached, so
/// the robot pivots on the stopped wheel); each pulse is held dwellS and the yaw rate over that
/// step is read from the ground-truth heading. Same pulse steps as the real sweep.
Sweep simulateSweep(const RobotConfig& robot, Side motor, const std::vector<double>& pulsesUs, double dwellS,
                    uint32_t seed);

/// What the fidelity rows compare. Dead-band edges and saturation come from the library's own
/// sweep analysis (encoderless::fitSweep), applied identically to real and simulated sweeps.
struct SweepFeatures {
  bool ok = false;
  double deadLowUs = 0, deadHighUs = 0;  // lowest / highest pulse of the dead band
  double rate1300 = 0, rate1650 = 0;     // mean rate of the samples within 6 us of the pulse
  double satLow = 0, satHigh = 0;        // median |rate| of the sweep's outer tenths
};
SweepFeatures sweepFeatures(const Sweep& s);

// ---------------------------------------------------------------- IR ranger
struct IrWindow {
  double minV = 0, maxV = 0, meanV = 0;
};
/// The robot faces a wall with its IR sensor distanceCm away; after warm-up the ADC is read every
/// readEveryMs for windowMs (the real logs: min and max over a 300 ms window).
IrWindow simulateIrWindow(const RobotConfig& robot, double distanceCm, double windowMs, double readEveryMs,
                          uint32_t seed);

struct IrLogRow {
  double distanceCm, minV, maxV;
};
/// ir_*.csv (distance_cm, adc_min, adc_max) in volts (count * 5 / 1024).
std::vector<IrLogRow> loadIrLog(const std::string& path);

// ---------------------------------------------------------------- straight line with heading held
/// The thesis's per-motor, per-direction servo map (GNBot firmware steps B and C): a line from the
/// dead-zone edge (first |rate| >= 0.15 rad/s, 1 us steps every ~50 ms from 1472 us) to the rate
/// measured at 1650 / 1300 us; "cw" is the direction with a positive (clockwise) rate.
struct ThesisDirection {
  double zeroUs = 1500, maxUs = 1500, maxRadS = 0;
};
struct ThesisMaps {
  bool ok = false;
  std::string why;
  ThesisDirection cw[2], ccw[2];  // [Side]
  double maxWRadS = 0;            // smallest |top rate| of the four directions
  /// Pulse for a rotation-rate contribution (rad/s, clockwise positive); 0 = detach (|w| < 0.001).
  uint16_t pulseFor(Side s, double wRadS) const;
};
/// Runs steps B and C of the thesis firmware on a fresh world of this robot, yaw read at the
/// DMP's 50 Hz packet times from the ground truth.
ThesisMaps thesisMotorCalibration(const RobotConfig& robot, uint32_t seed);

/// Drives straight with the thesis's rule servo1 = v + c, servo2 = v - c (c = +cmd forward,
/// -cmd backward, through the maps; v from a heading P controller at ~50 Hz) and returns the
/// ground-truth speed along the start heading, cm/s (forward positive), after settleS, over measureS.
double simulateStraightSpeed(const RobotConfig& robot, const ThesisMaps& maps, double cmdRadS, bool forward,
                             uint32_t seed, double settleS = 1.5, double measureS = 4.0);

struct SpeedLogRow {
  double cmdRadS, backwardCmS, forwardCmS;
};
/// linear_speed_*.csv.
std::vector<SpeedLogRow> loadSpeedLog(const std::string& path);

}  // namespace sim

#endif  // ENCODERLESS_SIM_FIDELITY_EXPERIMENTS_H
