#include "fidelity/derive.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "fidelity/experiments.h"
#include "robot_config.h"
#include "support/csv_table.h"

namespace sim {
namespace {

using encoderless::testsupport::CsvTable;

struct Slopes {
  double sxyF = 0, sxyB = 0, sxx = 0;
  void add(const std::vector<SpeedLogRow>& rows) {
    for (const SpeedLogRow& r : rows) {
      if (r.cmdRadS < 0.2 - 1e-9 || r.cmdRadS > 1.0 + 1e-9) continue;
      sxyF += r.cmdRadS * r.forwardCmS;
      sxyB += r.cmdRadS * -r.backwardCmS;
      sxx += r.cmdRadS * r.cmdRadS;
    }
  }
  double fw() const { return sxx > 0 ? sxyF / sxx : 0; }
  double bw() const { return sxx > 0 ? sxyB / sxx : 0; }
};

// Sum of squared errors of sat * tanh(slope * u / sat) against |rate| at distance u from the edge.
double tanhSse(const std::vector<std::pair<double, double>>& pts, double slope, double sat) {
  double e = 0;
  for (const auto& p : pts) {
    const double d = sat * std::tanh(slope * p.first / sat) - p.second;
    e += d * d;
  }
  return e;
}

void fitTanh(const std::vector<std::pair<double, double>>& pts, double* slope, double* sat) {
  double bs = 0.01, bm = 1.8, best = 1e300;
  for (double m = 1.0; m <= 2.6; m += 0.02)
    for (double s = 0.002; s <= 0.03; s += 0.0002) {
      const double e = tanhSse(pts, s, m);
      if (e < best) best = e, bs = s, bm = m;
    }
  const double s0 = bs, m0 = bm;
  for (double m = m0 - 0.02; m <= m0 + 0.02; m += 0.001)
    for (double s = s0 - 0.0002; s <= s0 + 0.0002; s += 0.000005) {
      const double e = tanhSse(pts, s, m);
      if (e < best) best = e, bs = s, bm = m;
    }
  *slope = bs;
  *sat = bm;
}

// Mean over [a, b] of R * (1 - exp(-(t - t0) / tau)) for t > t0 (0 before), with R = 1.
double stepMean(double a, double b, double t0, double tau) {
  if (b <= t0) return 0;
  const double a2 = a > t0 ? a : t0;
  return ((b - a2) - tau * (std::exp(-(a2 - t0) / tau) - std::exp(-(b - t0) / tau))) / (b - a);
}

// Time constant (ms) of the yaw rate's rise after the saturated command of a step-response log.
double fitLagMs(const std::string& path) {
  CsvTable t(path);
  const int tc = t.column("millis"), yc = t.column("yaw_rad"), uc = t.column("motor_input_rad_s");
  if (tc < 0 || yc < 0 || uc < 0 || t.rows() < 10) return 0;
  const double u0 = t.number(0, uc);
  std::vector<double> ts, rs;
  for (size_t r = 0; r + 1 < t.rows() && std::fabs(t.number(r + 1, uc) - u0) < 1e-6; ++r) {
    ts.push_back(t.number(r, tc));
    rs.push_back((t.number(r + 1, yc) - t.number(r, yc)) / (t.number(r + 1, tc) - t.number(r, tc)) * 1000.0);
    if (r + 1 < t.rows()) ts.push_back(t.number(r + 1, tc));
    ts.pop_back();
  }
  if (rs.size() < 4) return 0;
  std::vector<double> a, b;
  for (size_t i = 0; i < rs.size(); ++i) {
    a.push_back(t.number(i, tc));
    b.push_back(t.number(i + 1, tc));
  }
  double bestTau = 0, best = 1e300;
  for (double t0 = a[0]; t0 <= a[0] + 150; t0 += 0.5)
    for (double tau = 2; tau <= 150; tau += 0.5) {
      double smr = 0, smm = 0;
      std::vector<double> m(rs.size());
      for (size_t i = 0; i < rs.size(); ++i) {
        m[i] = stepMean(a[i], b[i], t0, tau);
        smr += m[i] * rs[i];
        smm += m[i] * m[i];
      }
      if (smm <= 0) continue;
      const double R = smr / smm;
      double e = 0;
      for (size_t i = 0; i < rs.size(); ++i) e += (R * m[i] - rs[i]) * (R * m[i] - rs[i]);
      if (e < best) best = e, bestTau = tau;
    }
  return bestTau;
}

IrDerivation fitIr(const std::string& dir, const std::string& file) {
  IrDerivation d;
  d.file = file;
  const std::vector<IrLogRow> rows = loadIrLog(dir + "/" + file);
  if (rows.empty()) return d;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, spread = 0;
  int n = 0;
  for (const IrLogRow& r : rows) {
    const double v = 0.5 * (r.minV + r.maxV);
    if (r.distanceCm < 10) {
      if (v > d.peakV) d.peakV = v, d.peakCm = r.distanceCm;
      continue;
    }
    if (r.distanceCm > 65) continue;
    const double x = 1.0 / r.distanceCm;
    sx += x, sy += v, sxx += x * x, sxy += x * v, spread += r.maxV - r.minV;
    ++n;
  }
  d.contactV = 0.5 * (rows.front().minV + rows.front().maxV);
  d.points = n;
  if (n >= 2) {
    d.kVcm = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    d.cV = (sy - d.kVcm * sx) / n;
    d.noiseV = spread / n / 2.85;
  }
  return d;
}

}  // namespace

Derivation deriveFromData(const std::string& dir, const std::string& robotsDir) {
  Derivation d;
  Slopes table, foam;
  const std::vector<SpeedLogRow> s1 = loadSpeedLog(dir + "/linear_speed_1.csv"),
                                 s2 = loadSpeedLog(dir + "/linear_speed_2.csv"),
                                 s3 = loadSpeedLog(dir + "/linear_speed_3.csv");
  if (s1.empty() || s2.empty() || s3.empty()) {
    d.why = "linear_speed_{1,2,3}.csv missing in " + dir;
    return d;
  }
  table.add(s1);
  table.add(s2);
  foam.add(s3);
  d.tableForwardSlope = table.fw();
  d.tableBackwardSlope = table.bw();

  // The experiment simulated on a unit robot: gnbot's servo tables, d = 1 cm, no surface effects.
  RobotConfig unit = loadRobotFile(robotsDir + "/gnbot.robot");
  unit.separationCm = 1.0;
  unit.left.unitsSeparationCm = unit.right.unitsSeparationCm = 1.0;
  unit.surface = SurfaceParams();
  d.unitMaps = thesisMotorCalibration(unit, 1);
  if (!d.unitMaps.ok) {
    d.why = "simulated motor calibration failed: " + d.unitMaps.why;
    return d;
  }
  std::vector<SpeedLogRow> simRows;
  for (int i = 4; i <= 20; ++i) {  // the commands of the logs: 0.20, 0.25, ... 1.00 rad/s
    const double c = 0.05 * i;
    simRows.push_back({c, simulateStraightSpeed(unit, d.unitMaps, c, false, uint32_t(100 + i)),
                       simulateStraightSpeed(unit, d.unitMaps, c, true, uint32_t(200 + i))});
  }
  Slopes unitSlopes;
  unitSlopes.add(simRows);
  d.unitForwardSlope = unitSlopes.fw();
  d.unitBackwardSlope = unitSlopes.bw();
  const double af = table.fw() / unitSlopes.fw(), ab = table.bw() / unitSlopes.bw();
  d.separationCm = 0.5 * (af + ab);
  d.tableForwardFactor = af / d.separationCm;
  d.tableBackwardFactor = ab / d.separationCm;
  const double ff = foam.fw() / unitSlopes.fw(), fb = foam.bw() / unitSlopes.bw();
  d.foamForwardFactor = ff / d.separationCm;
  d.foamBackwardFactor = fb / d.separationCm;

  // Bigger wheel: ratio of |rate| at the same pulses, left motor.
  const Sweep same = loadSweep(dir + "/motor_sweep_same_wheels.csv", Side::Left),
              big = loadSweep(dir + "/motor_sweep_bigger_left_wheel.csv", Side::Left);
  std::map<long, double> sameAt;
  for (const SweepPoint& p : same) sameAt[std::lround(p.pulseUs)] = std::fabs(p.rateRadS);
  double sbs = 0, sss = 0;
  for (const SweepPoint& p : big) {
    auto it = sameAt.find(std::lround(p.pulseUs));
    if (it == sameAt.end() || it->second < 0.3) continue;
    sbs += std::fabs(p.rateRadS) * it->second;
    sss += it->second * it->second;
  }
  if (sss <= 0) {
    d.why = "motor sweep files missing in " + dir;
    return d;
  }
  d.biggerWheelRatio = sbs / sss;

  // Parametric servo from both motors of the equal-wheel sweep.
  std::vector<std::pair<double, double>> lo, hi;
  double dl = 0, dh = 0;
  for (Side s : {Side::Left, Side::Right}) {
    const Sweep sw = loadSweep(dir + "/motor_sweep_same_wheels.csv", s);
    const SweepFeatures f = sweepFeatures(sw);
    if (!f.ok) {
      d.why = "cannot analyse motor_sweep_same_wheels.csv";
      return d;
    }
    dl += 0.5 * f.deadLowUs;
    dh += 0.5 * f.deadHighUs;
  }
  d.deadLowUs = std::round(dl);
  d.deadHighUs = std::round(dh);
  for (Side s : {Side::Left, Side::Right})
    for (const SweepPoint& p : loadSweep(dir + "/motor_sweep_same_wheels.csv", s)) {
      if (p.pulseUs < d.deadLowUs) lo.push_back({d.deadLowUs - p.pulseUs, std::fabs(p.rateRadS)});
      if (p.pulseUs > d.deadHighUs) hi.push_back({p.pulseUs - d.deadHighUs, std::fabs(p.rateRadS)});
    }
  fitTanh(lo, &d.slopeLow, &d.satLow);
  fitTanh(hi, &d.slopeHigh, &d.satHigh);

  const double l2 = fitLagMs(dir + "/yaw_step_response_2.csv"), l3 = fitLagMs(dir + "/yaw_step_response_3.csv");
  d.lagMs = 0.5 * (l2 + l3);

  for (const char* f : {"ir_robot1.csv", "ir_robot2.csv", "ir_sensor_a.csv", "ir_robot2_b.csv"}) d.ir.push_back(fitIr(dir, f));
  d.ok = d.lagMs > 0 && d.ir.size() == 4 && d.ir[0].points > 0;
  if (!d.ok) d.why = "step-response or IR logs missing in " + dir;
  return d;
}

std::string Derivation::report() const {
  std::string o;
  char b[256];
  auto line = [&](const char* key, double v, const char* fmt, const std::string& why) {
    char val[64];
    std::snprintf(val, sizeof val, fmt, v);
    std::snprintf(b, sizeof b, "%-34s %-10s # %s\n", key, val, why.c_str());
    o += b;
  };
  o += "# gnbot.robot (robot 2 of the thesis: equal wheels, lab table)\n";
  std::snprintf(b, sizeof b,
                "linear_speed_1+2 slopes fw %.3f bw %.3f cm/s per rad/s over simulated unit-d slopes fw %.3f bw %.3f",
                tableForwardSlope, tableBackwardSlope, unitForwardSlope, unitBackwardSlope);
  line("wheel.separation_cm", separationCm, "%.2f", b);
  line("surface.forward_factor", tableForwardFactor, "%.3f", "forward ratio / d");
  line("surface.backward_factor", tableBackwardFactor, "%.3f", "backward ratio / d");
  line("servo.both.lag_ms", lagMs, "%.0f", "rise of the yaw rate in yaw_step_response_2/3 (saturated command)");
  const IrDerivation& r2 = ir[1];
  line("ir.k_v_cm", r2.kVcm, "%.2f", "ir_robot2.csv least squares 10..65 cm");
  line("ir.c_v", r2.cV, "%.3f", "ir_robot2.csv least squares 10..65 cm");
  line("ir.peak_v", r2.peakV, "%.2f", "ir_robot2.csv highest reading below 10 cm");
  line("ir.peak_cm", r2.peakCm, "%.0f", "ir_robot2.csv where");
  line("ir.contact_v", r2.contactV, "%.2f", "ir_robot2.csv at 1 cm");
  line("ir.noise_v", r2.noiseV, "%.3f", "ir_robot2.csv mean min-max spread / 2.85");
  o += "# foam.robot\n";
  line("surface.forward_factor", foamForwardFactor, "%.3f", "linear_speed_3 (foam) forward ratio / d");
  line("surface.backward_factor", foamBackwardFactor, "%.3f", "linear_speed_3 (foam) backward ratio / d");
  for (int si = 0; si < 2; ++si) {
    std::snprintf(b, sizeof b,
                  "#   simulated thesis maps, %s motor: cw zero %.0f us, %.3f rad/s at %.0f us; ccw zero %.0f us, %.3f rad/s at %.0f us\n",
                  si == 0 ? "left" : "right", unitMaps.cw[si].zeroUs, unitMaps.cw[si].maxRadS, unitMaps.cw[si].maxUs,
                  unitMaps.ccw[si].zeroUs, unitMaps.ccw[si].maxRadS, unitMaps.ccw[si].maxUs);
    o += b;
  }
  o += "# bigger_left_wheel.robot / bigger_right_wheel.robot (x the gnbot wheel radius)\n";
  line("wheel ratio", biggerWheelRatio, "%.3f", "|rate| bigger_left / same_wheels, left motor, |rate| > 0.3");
  o += "# equal_wheels.robot (parametric servo, tanh knee, from both motors of motor_sweep_same_wheels)\n";
  std::snprintf(b, sizeof b, "%-34s %.0f %.0f\n", "servo.both.dead_band_us", deadLowUs, deadHighUs);
  o += b;
  std::snprintf(b, sizeof b, "%-34s %.5f %.5f\n", "servo.both.slope", slopeLow, slopeHigh);
  o += b;
  std::snprintf(b, sizeof b, "%-34s %.3f %.3f\n", "servo.both.saturation", satLow, satHigh);
  o += b;
  for (const IrDerivation& r : ir) {
    std::snprintf(b, sizeof b, "# %s: ir.k_v_cm %.2f  ir.c_v %.3f  ir.peak_v %.2f  ir.peak_cm %.0f  ir.contact_v %.2f  ir.noise_v %.3f  (%d points)\n",
                  r.file.c_str(), r.kVcm, r.cV, r.peakV, r.peakCm, r.contactV, r.noiseV, r.points);
    o += b;
  }
  return o;
}

}  // namespace sim
