#include "recorder.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "geometry.h"

namespace sim {

std::string TruthRecorder::csv() const {
  std::string out = "t_s,x_cm,y_cm,heading_deg,left_cm_s,right_cm_s\n";
  char buf[160];
  for (const TruthSample& s : samples_) {
    std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", s.tS, s.xCm, s.yCm, radToDeg(s.headingRad),
                  s.leftCmS, s.rightCmS);
    out += buf;
  }
  return out;
}

bool TruthRecorder::writeCsv(const std::string& path) const {
  std::ofstream f(path.c_str());
  if (!f) return false;
  f << csv();
  return bool(f);
}

bool makeDirs(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  return std::filesystem::is_directory(path, ec);
}

}  // namespace sim
