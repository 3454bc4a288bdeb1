#include "models/sharp_ir_model.h"

#include <algorithm>
#include <cmath>

namespace sim {

SharpIrModel::SharpIrModel(const SharpIrParams& p, uint64_t seed) : p_(p), rng_(seed) {
  cycleMs_ = p.periodMs + p.periodSpreadMs * uni_(rng_);
  if (cycleMs_ < 1.0) cycleMs_ = 1.0;
  // The first output appears one cycle (plus up to 5 ms, datasheet) after power-up.
  nextUs_ = uint64_t((cycleMs_ + 5.0) * 1000.0);
}

double SharpIrModel::curveVolts(double d) const {
  if (p_.useTable) {
    const auto& x = p_.tableCm;
    const auto& y = p_.tableV;
    if (x.empty()) return 0;
    if (d < 0 || d >= x.back()) return y.back();
    if (d <= x.front()) return y.front();
    const size_t i = size_t(std::upper_bound(x.begin(), x.end(), d) - x.begin());
    const double f = (d - x[i - 1]) / (x[i] - x[i - 1]);
    return y[i - 1] + f * (y[i] - y[i - 1]);
  }
  const double tail = p_.tailV >= 0 ? p_.tailV : p_.kVcm / p_.farCm + p_.cV;
  if (d < 0 || d >= p_.farCm) return tail;
  if (d >= p_.peakCm) return std::min(p_.kVcm / d + p_.cV, p_.peakV);
  const double atPeak = std::min(p_.kVcm / p_.peakCm + p_.cV, p_.peakV);
  return p_.contactV + (atPeak - p_.contactV) * d / p_.peakCm;
}

double SharpIrModel::beamVolts(double d, double inc, bool hit) const {
  if (!hit || inc > p_.maxIncidenceDeg * 3.14159265358979323846 / 180.0) return curveVolts(-1);
  // A slanted wall spreads the spot along the beam; the triangulation then reads a little long.
  const double k = (1.0 - std::cos(inc)) / (1.0 - std::sqrt(0.5));
  return curveVolts(d * (1.0 + p_.incidenceError * k));
}

void SharpIrModel::measure(uint64_t nowUs, double d, double inc, bool hit) {
  out_ = std::max(0.0, beamVolts(d, inc, hit) + p_.noiseV * norm_(rng_));
  ++count_;
  double next = cycleMs_ + p_.periodJitterMs * uni_(rng_);
  if (next < 1.0) next = 1.0;
  nextUs_ = nowUs + uint64_t(next * 1000.0);
}

uint16_t SharpIrModel::adcRead() {
  double c = out_ * 1024.0 / p_.vrefV;
  if (p_.adcNoiseCounts > 0) c += p_.adcNoiseCounts * norm_(rng_);
  c = std::floor(c);
  if (c < 0) c = 0;
  if (c > 1023) c = 1023;
  return uint16_t(c);
}

}  // namespace sim
