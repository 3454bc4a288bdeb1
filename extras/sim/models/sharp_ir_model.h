// Sharp GP2Y0A21YK0F infrared ranger: distance to the wall along its beam -> output volts, from the
// inverse curve v = K/d + C (capped at the peak, folding back below the peak distance, flat past
// the far limit) or from a measured table (distance -> volts); a new, noisy reading every
// ~38 ms that is held between updates; an incidence-angle effect; read through a 10-bit ADC.
// Host-only (C++17).
#ifndef ENCODERLESS_SIM_MODELS_SHARP_IR_MODEL_H
#define ENCODERLESS_SIM_MODELS_SHARP_IR_MODEL_H

#include <stdint.h>

#include <random>
#include <string>
#include <vector>

namespace sim {

struct SharpIrParams {
  bool useTable = false;
  std::vector<double> tableCm, tableV;  // sorted by distance; linear interpolation, clamped
  std::string tableSource;
  double kVcm = 21.6, cV = 0.16;        // inverse curve (thesis values)
  double peakV = 3.1, peakCm = 5.5;     // the curve is capped at peakV; below peakCm it folds back
  double contactV = 1.5;                // output with the wall touching the lens (fold-back end)
  double farCm = 80.0;                  // past this the output stays flat...
  double tailV = -1.0;                  // ...at this level (< 0: the curve's value at farCm)
  double noiseV = 0.025;                // per-measurement Gaussian noise, V
  double periodMs = 38.3;               // measuring cycle (datasheet 38.3 +- 9.6 ms)
  double periodSpreadMs = 0.0;          // this unit's cycle is drawn once in periodMs +- spread
  double periodJitterMs = 0.5;          // and each cycle varies by +- this (uniform)
  double maxIncidenceDeg = 70.0;        // beyond this the spot is lost: reads like no wall
  double incidenceError = 0.03;         // relative distance error at 45 deg incidence (grows as 1-cos)
  double mountXCm = 5.0, mountYCm = 0.0, mountAngleDeg = 0.0;  // in the robot frame (x forward, y left)
  double maxRangeCm = 300.0;            // walls further away are not seen
  double vrefV = 5.0;                   // ADC reference
  double adcNoiseCounts = 0.5;          // per-conversion noise, ADC counts (std)
};

class SharpIrModel {
 public:
  SharpIrModel() = default;
  SharpIrModel(const SharpIrParams& p, uint64_t seed);

  /// Noise-free output for a wall at distanceCm straight ahead (distanceCm < 0: nothing seen).
  double curveVolts(double distanceCm) const;
  /// Noise-free output for a beam hitting a wall at distanceCm with the given incidence angle.
  double beamVolts(double distanceCm, double incidenceRad, bool hit) const;

  /// True when a new measurement is due at nowUs.
  bool due(uint64_t nowUs) const { return nowUs >= nextUs_; }
  /// Take the measurement that completes at nowUs (noise added) and schedule the next.
  void measure(uint64_t nowUs, double distanceCm, double incidenceRad, bool hit);
  /// Output held since the last measurement, V (0 before the first one).
  double outputVolts() const { return out_; }
  /// One 10-bit conversion of the held output (0..1023), with ADC noise.
  uint16_t adcRead();
  double cyclePeriodMs() const { return cycleMs_; }
  uint64_t measurements() const { return count_; }
  const SharpIrParams& params() const { return p_; }

 private:
  SharpIrParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> norm_{0.0, 1.0};
  std::uniform_real_distribution<double> uni_{-1.0, 1.0};
  double cycleMs_ = 38.3;
  uint64_t nextUs_ = 0;
  uint64_t count_ = 0;
  double out_ = 0;
};

}  // namespace sim

#endif  // ENCODERLESS_SIM_MODELS_SHARP_IR_MODEL_H
