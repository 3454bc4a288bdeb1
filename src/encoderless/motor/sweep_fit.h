// Fit a ServoMap from a whole response sweep of one servo (pulse against the robot's yaw rate while
// the other wheel stands still): the dead band is found from the data, then each direction's line
// is the least-squares fit over its linear region, from the dead-band edge up to where the response
// reaches a fraction of its saturation level.
#ifndef ENCODERLESS_MOTOR_SWEEP_FIT_H
#define ENCODERLESS_MOTOR_SWEEP_FIT_H

#include <math.h>
#include <stdint.h>

#include "../core/line_fit.h"
#include "../core/numeric.h"
#include "../core/stats.h"
#include "../core/status.h"
#include "servo_map.h"

namespace encoderless {

struct SweepFitConfig {
  /// First guess of the dead band: |rate| below this fraction of the saturation level.
  float roughBandFraction = 0.05f;
  /// The final motion threshold is this many RMS noise levels of the dead band's inner half...
  float noiseMultiple = 8.0f;
  /// ...but never below this (rad/s): a perfectly quiet gyro must not make the threshold zero.
  float minThresholdRadS = 0.005f;
  /// The linear region ends where |rate| first reaches this fraction of the saturation level.
  float linearFraction = 0.75f;
  /// Fewest points a direction's line may be fitted on.
  uint8_t minLinePoints = 4;
};

/// What the sweep fit found, with units in the names. map is valid only when status is Ok.
struct SweepFitResult {
  Status status;           ///< Ok, InvalidArgument (unsorted/too short), NoMotion (a side never moved)
  ServoMap map;
  uint16_t deadBandLowUs;  ///< lowest pulse of the dead band (the next one down moved)
  uint16_t deadBandHighUs; ///< highest pulse of the dead band
  float noiseRadS;         ///< RMS rate inside the dead band
  float thresholdRadS;     ///< |rate| above which a sample counted as moving
  float saturationLowRadS; ///< median |rate| of the lowest-pulse tenth of the sweep
  float saturationHighRadS;///< median |rate| of the highest-pulse tenth
  float residualLowRadS;   ///< RMS residual of the line below the dead band
  float residualHighRadS;  ///< RMS residual of the line above the dead band
};

namespace detail {

/// Median of |rate[i]| for i in [from, from + n), n <= 32 (a copy is sorted).
inline float medianAbs(const float* rate, uint16_t from, uint16_t n) {
  float tmp[32];
  if (n > 32) n = 32;
  for (uint16_t i = 0; i < n; ++i) tmp[i] = absOf(rate[from + i]);
  return n ? medianInPlace(tmp, uint8_t(n)) : 0.0f;
}

/// Least-squares line over samples [a, b] (inclusive, any order), as a ServoDirection whose top is
/// the sample at `top`. Residual RMS into *rms.
inline ServoDirection fitDirection(const uint16_t* pulseUs, const float* rate, uint16_t a, uint16_t b,
                                   uint16_t top, float* rms) {
  LineFit f;
  for (uint16_t i = a; i <= b; ++i) f.add(float(pulseUs[i]), rate[i]);
  ServoDirection d = {0.0f, 0.0f, 0.0f};
  *rms = f.residualRms();
  const float s = f.slope();
  if (!f.valid() || s == 0.0f) return d;
  d.zeroPulseUs = -f.intercept() / s;
  d.topPulseUs = float(pulseUs[top]);
  d.topRateRadS = f.predict(d.topPulseUs);
  return d;
}

}  // namespace detail

/// Fit a map from n samples sorted by ascending pulse (µs) with the yaw rate seen at each (rad/s,
/// CCW positive). The sweep must reach past the dead band on both sides. Blocks on nothing; the
/// samples are read only. Returns the result with a status (see SweepFitResult).
inline SweepFitResult fitSweep(const uint16_t* pulseUs, const float* rateRadS, uint16_t n,
                               const SweepFitConfig& cfg = SweepFitConfig()) {
  SweepFitResult r;
  r.status = Status::InvalidArgument;
  r.deadBandLowUs = r.deadBandHighUs = 0;
  r.noiseRadS = r.thresholdRadS = r.saturationLowRadS = r.saturationHighRadS = 0.0f;
  r.residualLowRadS = r.residualHighRadS = 0.0f;
  if (n < 20) return r;
  for (uint16_t i = 1; i < n; ++i)
    if (pulseUs[i] < pulseUs[i - 1] || !isFiniteF(rateRadS[i])) return r;
  if (!isFiniteF(rateRadS[0])) return r;

  // Saturation levels from the two outermost tenths of the sweep.
  uint16_t tenth = n / 10;
  if (tenth > 32) tenth = 32;
  r.saturationLowRadS = detail::medianAbs(rateRadS, 0, tenth);
  r.saturationHighRadS = detail::medianAbs(rateRadS, uint16_t(n - tenth), tenth);
  const float sat = minOf(r.saturationLowRadS, r.saturationHighRadS);
  r.status = Status::NoMotion;
  if (!(sat > cfg.minThresholdRadS)) return r;

  // Rough dead band: the run of small |rate| around the quietest sample nearest the sweep's middle.
  const float rough = cfg.roughBandFraction * sat;
  uint16_t centre = 0;
  float best = -1.0f;
  for (uint16_t i = 0; i < n; ++i) {
    if (absOf(rateRadS[i]) >= rough) continue;
    // Prefer the longest quiet run: score a sample by how many quiet neighbours it has.
    uint16_t lo = i, hi = i;
    while (lo > 0 && absOf(rateRadS[lo - 1]) < rough) --lo;
    while (hi + 1 < n && absOf(rateRadS[hi + 1]) < rough) ++hi;
    const float score = float(hi - lo);
    if (score > best) {
      best = score;
      centre = uint16_t((lo + hi) / 2);
    }
    i = hi;  // the rest of this run scores the same
  }
  if (best < 0.0f) return r;
  uint16_t lo = centre, hi = centre;
  while (lo > 0 && absOf(rateRadS[lo - 1]) < rough) --lo;
  while (hi + 1 < n && absOf(rateRadS[hi + 1]) < rough) ++hi;

  // Noise from the inner half of the rough band, and the final motion threshold.
  const uint16_t q = uint16_t((hi - lo) / 4);
  float ss = 0.0f;
  uint16_t m = 0;
  for (uint16_t i = uint16_t(lo + q); i <= hi - q; ++i, ++m) ss += rateRadS[i] * rateRadS[i];
  r.noiseRadS = m ? sqrtf(ss / float(m)) : 0.0f;
  r.thresholdRadS = maxOf(cfg.noiseMultiple * r.noiseRadS, cfg.minThresholdRadS);

  // Walk out from the centre to the first of two consecutive samples above the threshold on each
  // side (one noisy sample inside the band does not end it).
  const float thr = r.thresholdRadS;
  uint16_t edgeLo = centre;  // first moving sample below the band
  while (edgeLo >= 2 && !(absOf(rateRadS[edgeLo - 1]) > thr && absOf(rateRadS[edgeLo - 2]) > thr)) --edgeLo;
  uint16_t edgeHi = centre;
  while (edgeHi + 2 < n && !(absOf(rateRadS[edgeHi + 1]) > thr && absOf(rateRadS[edgeHi + 2]) > thr)) ++edgeHi;
  if (edgeLo < 2 || edgeHi + 2 >= n) return r;
  r.deadBandLowUs = pulseUs[edgeLo];
  r.deadBandHighUs = pulseUs[edgeHi];
  --edgeLo;  // now the first moving samples
  ++edgeHi;

  // Linear regions: from the edge out to where |rate| first reaches linearFraction of saturation.
  uint16_t topLo = edgeLo;
  while (topLo > 0 && absOf(rateRadS[topLo]) < cfg.linearFraction * r.saturationLowRadS) --topLo;
  uint16_t topHi = edgeHi;
  while (topHi + 1 < n && absOf(rateRadS[topHi]) < cfg.linearFraction * r.saturationHighRadS) ++topHi;
  if (edgeLo - topLo + 1 < cfg.minLinePoints || topHi - edgeHi + 1 < cfg.minLinePoints) return r;

  const ServoDirection low = detail::fitDirection(pulseUs, rateRadS, topLo, edgeLo, topLo, &r.residualLowRadS);
  const ServoDirection high = detail::fitDirection(pulseUs, rateRadS, edgeHi, topHi, topHi, &r.residualHighRadS);
  const bool lowPositive = low.topRateRadS > 0.0f;
  r.status = lowPositive ? r.map.set(low, high) : r.map.set(high, low);
  return r;
}

}  // namespace encoderless

#endif  // ENCODERLESS_MOTOR_SWEEP_FIT_H
