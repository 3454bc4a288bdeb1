// The thesis's evaluation metrics, computed on true paths (what its ceiling camera measured).
#ifndef ENCODERLESS_SIM_MAINJOB_METRICS_H
#define ENCODERLESS_SIM_MAINJOB_METRICS_H

#include <vector>

#include "session.h"

namespace mainjob {

/// Distance from the first to the last point, cm (a square's closure error).
double closureCm(const Path& p);

/// Least-squares circle through the points (Kasa fit): centre and diameter, cm.
struct Circle {
  double cx = 0, cy = 0, diameterCm = 0;
  bool ok = false;
};
Circle fitCircle(const Path& p);

/// A straight line of `lengthCm` commanded from the first point along its heading: where it
/// ended against where it should have, cm (total, and the part across the line).
struct LineError {
  double totalCm = 0, lateralCm = 0, alongCm = 0;
};
LineError lineError(const Path& p, double lengthCm);

/// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y);

/// Wall-bounce path quality: how straight the straight legs are (median over legs longer than
/// 30 cm of the largest deviation from the chord, per metre of leg) and how much of the arena was
/// visited (share of 20 cm cells).
struct SearchQuality {
  int legs = 0;
  double medianBendCmPerM = 0;
  double coverage = 0;
  double pathM = 0;
};
SearchQuality searchQuality(const Path& p, double arenaCm);

}  // namespace mainjob

#endif  // ENCODERLESS_SIM_MAINJOB_METRICS_H
