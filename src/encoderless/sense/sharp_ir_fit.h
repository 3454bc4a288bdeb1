// Fitting v = K/d + C to calibration points (distance in cm, output in volts): the thesis's
// two-point fit and a least-squares fit over any number of points. Each Sharp unit differs (K by
// up to ~10 %, C by ~0.15 V on the GNBot sensors), so fit each sensor once, with the robot placed
// at known distances from a wall (examples/IrSensorFit, or extras/tools/fit-ir on a logged CSV).
#ifndef ENCODERLESS_SENSE_SHARP_IR_FIT_H
#define ENCODERLESS_SENSE_SHARP_IR_FIT_H

#include <math.h>
#include <stdint.h>

#include "../core/line_fit.h"
#include "../core/numeric.h"
#include "../core/status.h"
#include "sharp_ir_model.h"

namespace encoderless {

/// The thesis's calibration distances: the ends of the most sensitive part of the curve.
constexpr float kSharpFitNearCm = 10.0f;
constexpr float kSharpFitFarCm = 40.0f;

/// Two-point fit (thesis): K = d1 (v1 - v2) / (1 - d1/d2), C = v2 - K/d2; exact at both points.
/// Sets K and C of model (its range is kept). InvalidArgument, model untouched, when a distance is
/// not > 0, the distances are equal, a value is not finite, or the voltage does not fall with
/// distance (K <= 0: not a Sharp curve, or the points sit on the fold-back).
inline Status fitSharpTwoPoint(float d1Cm, float v1, float d2Cm, float v2, SharpIrModel& model) {
  if (!(d1Cm > 0.0f) || !(d2Cm > 0.0f) || d1Cm == d2Cm || !isFiniteF(v1) || !isFiniteF(v2) ||
      !isFiniteF(d1Cm) || !isFiniteF(d2Cm))
    return Status::InvalidArgument;
  const float k = d1Cm * (v1 - v2) / (1.0f - d1Cm / d2Cm);
  if (!(k > 0.0f) || !isFiniteF(k)) return Status::InvalidArgument;
  model.setCurve(k, v2 - k / d2Cm);
  return Status::Ok;
}

/// Index of the point whose distance is nearest targetCm (the first on a tie); 0 when n == 0.
inline uint16_t sharpNearestPoint(const float* distancesCm, uint16_t n, float targetCm) {
  uint16_t best = 0;
  for (uint16_t i = 1; i < n; ++i)
    if (absOf(distancesCm[i] - targetCm) < absOf(distancesCm[best] - targetCm)) best = i;
  return best;
}

/// Two-point fit from a table of points, using the ones nearest 10 and 40 cm (what the thesis's
/// script did with its logged points). NotEnoughData when n < 2 or both picks are the same point;
/// otherwise as fitSharpTwoPoint().
inline Status fitSharpTwoPointNearest(const float* distancesCm, const float* volts, uint16_t n,
                                      SharpIrModel& model) {
  if (n < 2) return Status::NotEnoughData;
  const uint16_t a = sharpNearestPoint(distancesCm, n, kSharpFitNearCm);
  const uint16_t b = sharpNearestPoint(distancesCm, n, kSharpFitFarCm);
  if (a == b) return Status::NotEnoughData;
  return fitSharpTwoPoint(distancesCm[a], volts[a], distancesCm[b], volts[b], model);
}

/// Least-squares fit of v = K/d + C: v is linear in x = 1/d, so it is a line fit with slope K and
/// intercept C. It minimises the error in volts, which weighs far points more in cm (the curve is
/// flat there): fit over the range you will use (the thesis: 10-40 cm; the rated range 10-80 cm).
class SharpIrLeastSquares {
 public:
  void reset() { line_.reset(); }

  /// Add one calibration point. Returns false (point ignored) unless distanceCm > 0 and both are
  /// finite.
  bool add(float distanceCm, float volts) {
    if (!(distanceCm > 0.0f) || !isFiniteF(distanceCm) || !isFiniteF(volts)) return false;
    line_.add(1.0f / distanceCm, volts);
    return true;
  }

  uint16_t count() const { return line_.count(); }

  /// Sets K and C of model (range kept). NotEnoughData (model untouched) with fewer than two
  /// distinct distances; InvalidArgument when the fitted K <= 0 (voltage not falling with distance).
  Status fit(SharpIrModel& model) const {
    if (!line_.valid()) return Status::NotEnoughData;
    const float k = line_.slope();
    if (!(k > 0.0f) || !isFiniteF(k)) return Status::InvalidArgument;
    model.setCurve(k, line_.intercept());
    return Status::Ok;
  }

  /// RMS of the fit's residuals in volts (0 with fewer than three points).
  float residualRmsVolts() const { return line_.residualRms(); }

 private:
  LineFit line_;
};

/// Model distance minus true distance, cm, for a calibration point; NaN when the model gives no
/// finite distance for these volts (v <= C).
inline float sharpErrorCm(const SharpIrModel& model, float distanceCm, float volts) {
  return model.distanceCmUnchecked(volts) - distanceCm;
}

/// Largest |sharpErrorCm| over the points with loCm <= d <= hiCm (default: the thesis's 10-40 cm),
/// cm. INFINITY when the model has no distance for one of them; NaN when no point is in range.
inline float sharpMaxErrorCm(const SharpIrModel& model, const float* distancesCm, const float* volts,
                             uint16_t n, float loCm = kSharpFitNearCm, float hiCm = kSharpFitFarCm) {
  float worst = NAN;
  for (uint16_t i = 0; i < n; ++i) {
    if (!(distancesCm[i] >= loCm && distancesCm[i] <= hiCm)) continue;
    const float e = sharpErrorCm(model, distancesCm[i], volts[i]);
    const float a = isFiniteF(e) ? absOf(e) : INFINITY;
    if (isnan(worst) || a > worst) worst = a;
  }
  return worst;
}

}  // namespace encoderless

#endif  // ENCODERLESS_SENSE_SHARP_IR_FIT_H
