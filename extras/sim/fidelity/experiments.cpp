#include "fidelity/experiments.h"

#include <algorithm>
#include <cmath>

#include "encoderless/motor/sweep_fit.h"
#include "support/csv_table.h"

namespace sim {
namespace {

using encoderless::testsupport::CsvTable;

// The DMP delivers a packet every 20 ms (GNBot: FIFO rate 50 Hz); the firmware's readIMU waits for
// the next one. Yaw is returned in the DMP's convention (clockwise positive).
double readYawAtNextPacket(World& w) {
  const uint64_t next = (w.nowUs() / 20000 + 1) * 20000;
  w.advanceTo(next);
  return -w.pose().headingRad;
}

void write(World& w, Side s, uint16_t pulse) {
  if (pulse) w.servoWrite(s, pulse);
  else w.servoStop(s);
}

}  // namespace

Sweep loadSweep(const std::string& path, Side motor) {
  Sweep out;
  CsvTable t(path);
  if (!t.ok()) return out;
  const bool left = motor == Side::Left;
  int pc = -1, rc = -1, mc = t.column("motor");
  if (mc >= 0) {
    pc = t.column("pulse_us");
    rc = t.column("yaw_rate_rad_s");
  } else {
    pc = t.column(left ? "avgLmotorInput" : "avgRmotorInput");
    rc = t.column(left ? "avgSpeed_L" : "avgSpeed_R");
    if (rc < 0) rc = t.column("avgSpeed");  // single-motor early files
  }
  if (pc < 0 || rc < 0) return out;
  for (size_t r = 0; r < t.rows(); ++r) {
    if (mc >= 0 && t.text(r, mc) != (left ? "left" : "right")) continue;
    out.push_back({t.number(r, pc), t.number(r, rc)});
  }
  std::stable_sort(out.begin(), out.end(), [](const SweepPoint& a, const SweepPoint& b) { return a.pulseUs < b.pulseUs; });
  return out;
}

Sweep simulateSweep(const RobotConfig& robot, Side motor, const std::vector<double>& pulses, double dwellS,
                    uint32_t seed) {
  World w(robot, seed);
  w.setImuEnabled(false);
  const uint64_t dwellUs = uint64_t(std::llround(dwellS * 1e6));
  Sweep out;
  for (double p : pulses) {
    w.servoWrite(motor, uint16_t(std::lround(p)));
    const double h0 = w.pose().headingRad;
    w.advanceBy(dwellUs);
    out.push_back({p, -(w.pose().headingRad - h0) / dwellS});
  }
  return out;
}

SweepFeatures sweepFeatures(const Sweep& s) {
  SweepFeatures f;
  if (s.size() < 20 || s.size() > 60000) return f;
  std::vector<uint16_t> p;
  std::vector<float> r;
  for (const SweepPoint& q : s) {
    p.push_back(uint16_t(std::lround(q.pulseUs)));
    r.push_back(float(q.rateRadS));
  }
  const encoderless::SweepFitResult fit = encoderless::fitSweep(p.data(), r.data(), uint16_t(p.size()));
  if (fit.status != encoderless::Status::Ok) return f;
  f.ok = true;
  f.deadLowUs = fit.deadBandLowUs;
  f.deadHighUs = fit.deadBandHighUs;
  f.satLow = fit.saturationLowRadS;
  f.satHigh = fit.saturationHighRadS;
  auto near = [&](double at) {
    double sum = 0;
    int n = 0;
    for (const SweepPoint& q : s)
      if (std::fabs(q.pulseUs - at) <= 6.0) sum += q.rateRadS, ++n;
    return n ? sum / n : std::nan("");
  };
  f.rate1300 = near(1300);
  f.rate1650 = near(1650);
  return f;
}

IrWindow simulateIrWindow(const RobotConfig& robot, double distanceCm, double windowMs, double readEveryMs,
                          uint32_t seed) {
  World w(robot, seed);
  w.setImuEnabled(false);
  const SharpIrParams& ir = robot.ir;
  const double h = w.pose().headingRad, c = std::cos(h), s = std::sin(h);
  const Vec2 o{w.pose().xCm + c * ir.mountXCm - s * ir.mountYCm, w.pose().yCm + s * ir.mountXCm + c * ir.mountYCm};
  const double a = h + degToRad(ir.mountAngleDeg);
  const Vec2 d{std::cos(a), std::sin(a)}, n{-std::sin(a), std::cos(a)};
  const Vec2 m = o + distanceCm * d;
  w.addWall(m - 300.0 * n, m + 300.0 * n);
  w.advanceBy(200000);  // the sensor's first output, then a couple of cycles
  IrWindow out;
  out.minV = 1e9;
  out.maxV = -1e9;
  int k = 0;
  double sum = 0;
  const uint64_t every = uint64_t(readEveryMs * 1000);
  for (uint64_t t = 0; t < uint64_t(windowMs * 1000); t += every, ++k) {
    w.advanceBy(every);
    const double v = w.irAdc() * ir.vrefV / 1024.0;
    out.minV = std::min(out.minV, v);
    out.maxV = std::max(out.maxV, v);
    sum += v;
  }
  out.meanV = k ? sum / k : 0;
  return out;
}

std::vector<IrLogRow> loadIrLog(const std::string& path) {
  std::vector<IrLogRow> out;
  CsvTable t(path);
  const int d = t.column("distance_cm"), lo = t.column("adc_min"), hi = t.column("adc_max");
  if (d < 0 || lo < 0 || hi < 0) return out;
  for (size_t r = 0; r < t.rows(); ++r)
    out.push_back({t.number(r, d), t.number(r, lo) * 5.0 / 1024.0, t.number(r, hi) * 5.0 / 1024.0});
  return out;
}

uint16_t ThesisMaps::pulseFor(Side s, double wRadS) const {
  if (std::fabs(wRadS) < 0.001) return 0;
  const ThesisDirection& d = wRadS > 0 ? cw[int(s)] : ccw[int(s)];
  double p = d.zeroUs + wRadS * (d.maxUs - d.zeroUs) / d.maxRadS;
  p = std::min(2400.0, std::max(544.0, p));  // Servo.writeMicroseconds clamps to its limits
  return uint16_t(std::lround(p));
}

ThesisMaps thesisMotorCalibration(const RobotConfig& robot, uint32_t seed) {
  ThesisMaps m;
  World w(robot, seed);
  w.setImuEnabled(false);
  for (int si = 0; si < 2; ++si) {
    const Side s = Side(si);
    ThesisDirection dir[2];
    for (int k = 0; k < 2; ++k) {
      const int step = k == 0 ? +1 : -1;          // direction A then B
      const double topUs = k == 0 ? 1650 : 1300;  // step C's pulses
      // Step B: dead-zone search.
      double yawPrev = readYawAtNextPacket(w);
      uint64_t tPrev = w.nowUs();
      int pulse = 1472;
      double minSpeed = 0;
      bool found = false;
      for (int i = 0; i < 1000 && !found; ++i) {
        const double yaw = readYawAtNextPacket(w);
        const double rate = (yaw - yawPrev) / ((w.nowUs() - tPrev) * 1e-6);
        yawPrev = yaw;
        tPrev = w.nowUs();
        if (std::fabs(rate) >= 0.15) {
          minSpeed = rate;
          found = true;
          break;
        }
        w.servoWrite(s, uint16_t(pulse));
        pulse += step;
        w.advanceBy(50000);
      }
      w.servoStop(s);
      w.advanceBy(500000);
      if (!found) {
        m.why = std::string(si == 0 ? "left" : "right") + " motor never reached 0.15 rad/s";
        return m;
      }
      // Step C: the rate at the top of the linear region over one 0.5 s window.
      w.servoWrite(s, uint16_t(topUs));
      w.advanceBy(500000);
      const double y1 = readYawAtNextPacket(w);
      const uint64_t t1 = w.nowUs();
      w.advanceBy(500000);
      const double y2 = readYawAtNextPacket(w);
      const double maxSpeed = (y2 - y1) / ((w.nowUs() - t1) * 1e-6);
      w.servoStop(s);
      w.advanceBy(500000);
      dir[k].maxUs = topUs;
      dir[k].maxRadS = maxSpeed;
      // x-intercept of the line through (minPulse, minSpeed) and (top, maxSpeed).
      dir[k].zeroUs = std::round(pulse - minSpeed * (topUs - pulse) / (maxSpeed - minSpeed));
    }
    if (dir[0].maxRadS * dir[1].maxRadS >= 0) {
      m.why = "both directions of one motor turned the same way";
      return m;
    }
    const int cwk = dir[0].maxRadS > dir[1].maxRadS ? 0 : 1;
    m.cw[si] = dir[cwk];
    m.ccw[si] = dir[1 - cwk];
  }
  m.maxWRadS = 1e9;
  for (int si = 0; si < 2; ++si)
    m.maxWRadS = std::min({m.maxWRadS, std::fabs(m.cw[si].maxRadS), std::fabs(m.ccw[si].maxRadS)});
  m.ok = true;
  return m;
}

double simulateStraightSpeed(const RobotConfig& robot, const ThesisMaps& maps, double cmd, bool forward,
                             uint32_t seed, double settleS, double measureS) {
  World w(robot, seed);
  w.setImuEnabled(false);
  const double kp = 5.0;  // rad/s per rad of heading error (as in yaw_step_response_2.csv)
  const double target = readYawAtNextPacket(w);
  const double h0 = w.pose().headingRad;
  const double c = forward ? cmd : -cmd;
  const uint64_t tStart = w.nowUs(), tMeasure = tStart + uint64_t(settleS * 1e6),
                 tEnd = tMeasure + uint64_t(measureS * 1e6);
  bool measuring = false;
  Pose p0;
  uint64_t t0 = 0;
  while (w.nowUs() < tEnd) {
    if (!measuring && w.nowUs() >= tMeasure) {
      measuring = true;
      p0 = w.pose();
      t0 = w.nowUs();
    }
    const double yaw = readYawAtNextPacket(w);
    const double e = -wrapPi(yaw - target);
    const double v = std::max(-maps.maxWRadS, std::min(maps.maxWRadS, kp * e));
    write(w, Side::Left, maps.pulseFor(Side::Left, v + c));
    write(w, Side::Right, maps.pulseFor(Side::Right, v - c));
    w.advanceBy(10000);  // the firmware's delay(10)
  }
  const Pose p1 = w.pose();
  const double dt = (w.nowUs() - t0) * 1e-6;
  return ((p1.xCm - p0.xCm) * std::cos(h0) + (p1.yCm - p0.yCm) * std::sin(h0)) / dt;
}

std::vector<SpeedLogRow> loadSpeedLog(const std::string& path) {
  std::vector<SpeedLogRow> out;
  CsvTable t(path);
  const int c = t.column("cmd_rad_s"), b = t.column("speed_backward_cm_s"), f = t.column("speed_forward_cm_s");
  if (c < 0 || b < 0 || f < 0) return out;
  for (size_t r = 0; r < t.rows(); ++r) out.push_back({t.number(r, c), t.number(r, b), t.number(r, f)});
  return out;
}

}  // namespace sim
