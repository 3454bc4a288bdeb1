// See gyro_rows.h.
#include "fidelity/gyro_rows.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "fakes/fake_i2c_bus.h"
#include "models/mpu6050_model.h"
#include "svg_plot.h"

namespace sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSeeds = 32;

struct DriftLog {
  std::vector<double> tS, yawDeg;  // yaw CCW positive (the log's i2cdevlib yaw is clockwise positive)
};

DriftLog loadDriftLog(const std::string& path) {
  DriftLog log;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || !(line[0] >= '0' && line[0] <= '9')) continue;  // comment and header lines
    std::istringstream ss(line);
    double ms = 0, rad = 0;
    char comma = 0;
    if (ss >> ms >> comma >> rad) {
      log.tS.push_back(ms * 1e-3);
      log.yawDeg.push_back(-rad * 180.0 / kPi);
    }
  }
  return log;
}

// Least-squares slope of y against t over from <= t <= to (deg/s); NaN with fewer than 3 points.
double slope(const DriftLog& l, double from, double to) {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (size_t i = 0; i < l.tS.size(); ++i)
    if (l.tS[i] >= from && l.tS[i] <= to) {
      n += 1;
      st += l.tS[i];
      sy += l.yawDeg[i];
      stt += l.tS[i] * l.tS[i];
      sty += l.tS[i] * l.yawDeg[i];
    }
  if (n < 3) return NAN;
  return (n * sty - st * sy) / (n * stt - st * st);
}

// First time after 2 s where the rate over the following 0.5 s is below 1 deg/s.
double transientEnd(const DriftLog& l) {
  for (size_t i = 0; i < l.tS.size(); ++i) {
    if (l.tS[i] < 2.0) continue;
    for (size_t j = i + 1; j < l.tS.size(); ++j)
      if (l.tS[j] - l.tS[i] >= 0.5) {
        if (std::fabs((l.yawDeg[j] - l.yawDeg[i]) / (l.tS[j] - l.tS[i])) < 1.0) return l.tS[i];
        break;
      }
  }
  return NAN;
}

int32_t be32(const uint8_t* p) {
  return int32_t(uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]));
}

// The GNBot experiment on the model: power-up at t = 0, the DMP configured like the GNBot firmware
// (MotionApps 2.0 at 50 Hz, 200 Hz sampling, +-2000 deg/s) and enabled at enableS, the yaw of the
// newest packet logged at the real log's time stamps.
DriftLog simulate(const DriftLog& real, double enableS, uint32_t seed) {
  Mpu6050Params p;
  p.seed = seed;
  Mpu6050Model chip(p);
  encoderless::fakes::FakeI2cBus bus;
  bus.attach(p.address, &chip);
  auto wr = [&](uint8_t reg, uint8_t v) { bus.write(p.address, reg, &v, 1); };
  DriftLog out;
  uint64_t nowUs = 0;
  auto advanceTo = [&](double tS) {
    while (nowUs < uint64_t(tS * 1e6)) {
      chip.advanceUs(1000);
      nowUs += 1000;
    }
  };
  advanceTo(enableS - 0.5);
  wr(0x6B, 0x03);
  wr(0x19, 4);
  wr(0x1A, 0x01);
  wr(0x1B, 0x18);
  wr(0x23, 0x00);
  // A stand-in image: the model runs any upload (the real one is InvenSense's and not here).
  uint8_t chunk[16];
  for (uint16_t pos = 0; pos < 1929; pos = uint16_t(pos + 16)) {
    const uint8_t sel[2] = {uint8_t(pos >> 8), uint8_t(pos & 0xFF)};
    for (int i = 0; i < 16; ++i) chunk[i] = uint8_t(pos + i * 31);
    bus.write(p.address, 0x6D, sel, 2);
    bus.write(p.address, 0x6F, chunk, uint8_t(pos + 16 <= 1929 ? 16 : 1929 - pos));
  }
  const uint8_t rateSel[2] = {0x02, 0x16}, rate[2] = {0x00, 0x03};  // 200 / (1 + 3) = 50 Hz
  bus.write(p.address, 0x6D, rateSel, 2);
  bus.write(p.address, 0x6F, rate, 2);
  wr(0x70, 0x03);
  wr(0x71, 0x00);
  advanceTo(enableS);
  wr(0x6A, 0xCC);  // DMP on, FIFO on, DMP and FIFO reset
  double unwrapped = 0, last = 0;
  bool have = false;
  uint8_t pkt[42];
  for (double t : real.tS) {
    advanceTo(t);
    uint8_t c[2] = {0, 0};
    bus.read(p.address, 0x72, c, 2);
    uint16_t count = uint16_t(c[0] << 8 | c[1]);
    while (count >= 42) {
      bus.read(p.address, 0x74, pkt, 32);
      bus.read(p.address, 0x74, pkt + 32, 10);
      count = uint16_t(count - 42);
      const double w = be32(pkt) / 1073741824.0, x = be32(pkt + 4) / 1073741824.0;
      const double y = be32(pkt + 8) / 1073741824.0, z = be32(pkt + 12) / 1073741824.0;
      const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)) * 180.0 / kPi;
      if (have) {
        double d = yaw - last;
        while (d > 180) d -= 360;
        while (d <= -180) d += 360;
        unwrapped += d;
      } else {
        unwrapped = yaw;
        have = true;
      }
      last = yaw;
    }
    out.tS.push_back(t);
    out.yawDeg.push_back(unwrapped);
  }
  return out;
}

}  // namespace

FidelityRows gyroFidelityRows(const std::string& dataDir, const std::string& outDir,
                              std::vector<std::string>* plots) {
  FidelityRows rows;
  for (int n = 1; n <= 3; ++n) {
    const std::string file = "gyro_static_drift_" + std::to_string(n) + ".csv";
    const DriftLog real = loadDriftLog(dataDir + "/" + file);
    const std::string exp = "DMP yaw at rest: MPU6050 model vs " + file;
    if (real.tS.size() < 100) {
      rows.push_back(row(exp, "log missing or short", "", NAN, NAN, 0));
      continue;
    }
    // The log starts when the DMP was enabled: extrapolate its yaw back to zero.
    const double early = slope(real, real.tS.front(), real.tS.front() + 2.0);
    const double enableS = real.tS.front() - real.yawDeg.front() / early;
    const double endT = real.tS.back();
    double simTransient = 0, simEnd = 0, simSettled = 0;
    DriftLog first;
    for (int s = 0; s < kSeeds; ++s) {
      const DriftLog sim = simulate(real, enableS, uint32_t(1000 * n + s));
      simTransient += std::fabs(slope(sim, 5.0, 17.0)) / kSeeds;
      simEnd += transientEnd(sim) / kSeeds;
      simSettled += slope(sim, 23.0, endT) * 60.0 / kSeeds;
      if (s == 0) first = sim;
    }
    const double realTransient = std::fabs(slope(real, 5.0, 17.0));
    const double realEnd = transientEnd(real);
    const double realSettled = slope(real, 23.0, endT) * 60.0;
    rows.push_back(row(exp, "|drift rate| in the start-up transient, 5-17 s", "deg/s", simTransient, realTransient,
                       0.25 * realTransient));
    rows.push_back(row(exp, "end of the transient (rate < 1 deg/s)", "s", simEnd, realEnd, 0.25 * realEnd));
    char q[96];
    std::snprintf(q, sizeof q, "settled drift, 23-%.0f s (CCW positive)", endT);
    rows.push_back(row(exp, q, "deg/min", simSettled, realSettled, 0.25 * std::fabs(realSettled)));
    if (!outDir.empty()) {
      SvgPlot plot("DMP yaw at rest: MPU6050 model (seed " + std::to_string(1000 * n) + ") vs " + file, "time (s)",
                   "yaw (deg, CCW positive)");
      plot.addSeries("real (" + file + ")", real.tS, real.yawDeg);
      PlotStyle red;
      red.color = "#d62728";
      red.dashed = true;
      plot.addSeries("simulated", first.tS, first.yawDeg, red);
      const std::string f = outDir + "/gyro_static_drift_" + std::to_string(n) + ".svg";
      if (plot.write(f) && plots) plots->push_back(f);
    }
  }
  return rows;
}

}  // namespace sim
