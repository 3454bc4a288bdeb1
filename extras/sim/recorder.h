// Ground-truth recording: samples of the exact pose and wheel speeds over time, written as CSV
// (t_s, x_cm, y_cm, heading_deg, left_cm_s, right_cm_s). Host-only (C++17).
#ifndef ENCODERLESS_SIM_RECORDER_H
#define ENCODERLESS_SIM_RECORDER_H

#include <string>
#include <vector>

#include "world.h"

namespace sim {

class TruthRecorder {
 public:
  void add(const TruthSample& s) { samples_.push_back(s); }
  void clear() { samples_.clear(); }
  const std::vector<TruthSample>& samples() const { return samples_; }
  /// Writes every sample; returns false if the file cannot be written.
  bool writeCsv(const std::string& path) const;
  /// The same CSV as text.
  std::string csv() const;

 private:
  std::vector<TruthSample> samples_;
};

/// Creates a directory and its parents (like mkdir -p); false on failure.
bool makeDirs(const std::string& path);

}  // namespace sim

#endif  // ENCODERLESS_SIM_RECORDER_H
