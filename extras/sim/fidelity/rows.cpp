#include "fidelity/rows.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fidelity/experiments.h"
#include "robot_config.h"
#include "svg_plot.h"

#if defined(__has_include)
#if __has_include("fidelity/gyro_rows.h")
#include "fidelity/gyro_rows.h"
#define EL_SIM_HAVE_GYRO_ROWS 1
#endif
#endif

namespace sim {
namespace {

std::string stem(const std::string& file) {
  const size_t dot = file.rfind('.');
  return dot == std::string::npos ? file : file.substr(0, dot);
}

void xy(const Sweep& s, std::vector<double>& x, std::vector<double>& y) {
  for (const SweepPoint& p : s) {
    x.push_back(p.pulseUs);
    y.push_back(p.rateRadS);
  }
}

struct SweepCase {
  const char* robot;
  const char* file;
  const char* provenance;
};

}  // namespace

std::vector<RowGroup> pivotSweepGroups(const FidelityOptions& o) {
  static const SweepCase cases[] = {
      {"gnbot", "motor_sweep_same_wheels.csv", "circular: gnbot's servo tables are this file"},
      {"gnbot", "motor_sweep_fifth.csv", "held out: gnbot's tables (same_wheels) against an earlier, coarser sweep"},
      {"equal_wheels", "motor_sweep_fifth.csv",
       "held out: parametric servo fitted to same_wheels, compared with an earlier sweep"},
      {"bigger_left_wheel", "motor_sweep_bigger_left_wheel.csv",
       "partly circular: the left wheel ratio (1 number) was fitted to this file's left motor; "
       "the right motor is held out"},
      {"bigger_right_wheel", "motor_sweep_fourth.csv",
       "held out: the bigger-left wheel ratio moved to the right wheel, against an early sweep"},
  };
  std::vector<RowGroup> out;
  uint32_t seed = o.seed;
  for (const SweepCase& c : cases) {
    RowGroup g;
    g.title = std::string("pivot sweep: ") + c.robot + " vs " + c.file;
    g.provenance = c.provenance;
    const RobotConfig robot = loadRobotFile(o.robotsDir + "/" + c.robot + ".robot");
    SvgPlot plot(std::string("One-motor pivot sweep: ") + c.robot + " (simulated) vs " + c.file + " (real)",
                 "servo pulse (us)", "robot yaw rate, clockwise positive (rad/s)");
    for (Side side : {Side::Left, Side::Right}) {
      const char* sn = side == Side::Left ? "left" : "right";
      const Sweep real = loadSweep(o.dataDir + "/" + c.file, side);
      std::vector<double> pulses;
      for (const SweepPoint& p : real) pulses.push_back(p.pulseUs);
      // The real sweep took about 30 s per motor whatever its step (thesis).
      const double dwell = real.empty() ? 0.09 : 30.0 / double(real.size());
      const Sweep simd = simulateSweep(robot, side, pulses, dwell, seed++);
      const SweepFeatures fr = sweepFeatures(real), fs = sweepFeatures(simd);
      const std::string exp = g.title + ", " + sn + " motor";
      if (!fr.ok || !fs.ok) {
        g.rows.push_back(row(exp, "sweep analysis (fitSweep) failed", "", fs.ok, fr.ok, 0.5));
        continue;
      }
      g.rows.push_back(row(exp, "dead band low edge", "us", fs.deadLowUs, fr.deadLowUs, 10));
      g.rows.push_back(row(exp, "dead band high edge", "us", fs.deadHighUs, fr.deadHighUs, 10));
      g.rows.push_back(row(exp, "rate at 1300 us", "rad/s", fs.rate1300, fr.rate1300, 0.1 * std::fabs(fr.rate1300)));
      g.rows.push_back(row(exp, "rate at 1650 us", "rad/s", fs.rate1650, fr.rate1650, 0.1 * std::fabs(fr.rate1650)));
      g.rows.push_back(row(exp, "saturation, short pulses", "rad/s", fs.satLow, fr.satLow, 0.1 * fr.satLow));
      g.rows.push_back(row(exp, "saturation, long pulses", "rad/s", fs.satHigh, fr.satHigh, 0.1 * fr.satHigh));
      std::vector<double> rx, ry, sx, sy;
      xy(real, rx, ry);
      xy(simd, sx, sy);
      PlotStyle pr;
      pr.color = side == Side::Left ? "#d62728" : "#1f77b4";
      pr.markerPx = 1.8;
      plot.addPoints(std::string("real ") + sn, rx, ry, pr);
      PlotStyle ps;
      ps.color = side == Side::Left ? "#7f0000" : "#08306b";
      plot.addSeries(std::string("simulated ") + sn, sx, sy, ps);
    }
    if (!o.outDir.empty()) {
      const std::string f = o.outDir + "/sweep_" + c.robot + "_vs_" + stem(c.file) + ".svg";
      if (plot.write(f)) g.plots.push_back(f);
    }
    out.push_back(g);
  }
  return out;
}

std::vector<RowGroup> irGroups(const FidelityOptions& o) {
  struct IrCase {
    const char* robot;
    const char* file;
    bool counted;
    const char* provenance;
  };
  static const IrCase cases[] = {
      {"ir_robot1", "ir_robot1.csv", true, "partly circular: K and C fitted to these points (2 numbers, 8 points)"},
      {"ir_robot2", "ir_robot2.csv", true, "partly circular: K and C fitted to these points (2 numbers, 8 points)"},
      {"ir_sensor_a", "ir_sensor_a.csv", true, "partly circular: K and C fitted to these points (2 numbers, 7 points)"},
      {"ir_robot2", "ir_robot2_b.csv", false,
       "not counted: robot 2's fitted sensor against its second log (shows how much a sensor's curve moves)"},
  };
  std::vector<RowGroup> out;
  uint32_t seed = o.seed + 1000;
  for (const IrCase& c : cases) {
    RowGroup g;
    g.title = std::string("IR ranger: ") + c.robot + " vs " + c.file;
    g.provenance = c.provenance;
    g.counted = c.counted;
    const RobotConfig robot = loadRobotFile(o.robotsDir + "/" + c.robot + ".robot");
    const std::vector<IrLogRow> log = loadIrLog(o.dataDir + "/" + c.file);
    std::vector<double> dx, lo, hi, sd, sv, cd, cv;
    for (const IrLogRow& r : log) {
      if (r.distanceCm < 10 || r.distanceCm > 65) continue;
      const IrWindow w = simulateIrWindow(robot, r.distanceCm, 300, 10, seed++);
      char q[64];
      std::snprintf(q, sizeof q, "volts at %.0f cm (300 ms window centre)", r.distanceCm);
      g.rows.push_back(row(g.title, q, "V", 0.5 * (w.minV + w.maxV), 0.5 * (r.minV + r.maxV),
                           0.5 * (r.maxV - r.minV) + 0.05));
    }
    for (const IrLogRow& r : log) {
      dx.push_back(r.distanceCm);
      lo.push_back(r.minV);
      hi.push_back(r.maxV);
    }
    for (double d = 1; d <= 150; d += d < 12 ? 0.5 : 2) {
      const IrWindow w = simulateIrWindow(robot, d, 300, 10, seed++);
      sd.push_back(d);
      sv.push_back(0.5 * (w.minV + w.maxV));
    }
    if (!o.outDir.empty()) {
      SvgPlot p(std::string("Sharp GP2Y0A21YK0F: ") + c.robot + " (simulated) vs " + c.file + " (real)",
                "distance to the wall (cm)", "output (V)");
      PlotStyle a;
      a.color = "#1f77b4";
      p.addPoints("real min", dx, lo, a);
      a.color = "#d62728";
      p.addPoints("real max", dx, hi, a);
      PlotStyle s;
      s.color = "#2ca02c";
      p.addSeries("simulated (window centre)", sd, sv, s);
      const std::string f = o.outDir + "/ir_" + c.robot + "_vs_" + stem(c.file) + ".svg";
      if (p.write(f)) g.plots.push_back(f);
    }
    out.push_back(g);
  }
  return out;
}

std::vector<RowGroup> straightSpeedGroups(const FidelityOptions& o) {
  struct SpeedCase {
    const char* robot;
    const char* file;
    const char* provenance;
  };
  static const SpeedCase cases[] = {
      {"gnbot", "linear_speed_1.csv",
       "partly circular: d and the forward/backward factors are the mean slopes of linear_speed_1 and _2; "
       "tolerance 10 % combined in quadrature with the real run-to-run difference (linear_speed_1 vs _2)"},
      {"foam", "linear_speed_3.csv",
       "circular: the foam factors are this file's slopes relative to the table; tolerance 10 % combined in "
       "quadrature with the table's run-to-run difference (the only repeated real run)"},
  };
  std::vector<RowGroup> out;
  uint32_t seed = o.seed + 2000;
  // The real measurement's own repeatability: the same robot on the same table twice
  // (linear_speed_1 and _2). A row's tolerance is the 10 % combined (in quadrature) with that
  // run-to-run difference at the same command and direction: a model cannot match one log closer
  // than the robot matched itself.
  const std::vector<SpeedLogRow> run1 = loadSpeedLog(o.dataDir + "/linear_speed_1.csv"),
                                 run2 = loadSpeedLog(o.dataDir + "/linear_speed_2.csv");
  auto repeatability = [&](double cmd, bool forward) {
    for (const SpeedLogRow& a : run1)
      for (const SpeedLogRow& b : run2)
        if (std::fabs(a.cmdRadS - cmd) < 1e-6 && std::fabs(b.cmdRadS - cmd) < 1e-6) {
          const double x = forward ? a.forwardCmS : a.backwardCmS, y = forward ? b.forwardCmS : b.backwardCmS;
          return std::fabs(x) > 0 ? std::fabs(x - y) / std::fabs(x) : 0.0;
        }
    return 0.0;
  };
  for (const SpeedCase& c : cases) {
    RowGroup g;
    g.title = std::string("straight line, heading held: ") + c.robot + " vs " + c.file;
    g.provenance = c.provenance;
    const RobotConfig robot = loadRobotFile(o.robotsDir + "/" + c.robot + ".robot");
    const ThesisMaps maps = thesisMotorCalibration(robot, seed++);
    if (!maps.ok) {
      g.rows.push_back(row(g.title, "thesis motor calibration: " + maps.why, "", 0, 1, 0.5));
      out.push_back(g);
      continue;
    }
    std::vector<double> cx, rf, rb, sf, sb;
    for (const SpeedLogRow& r : loadSpeedLog(o.dataDir + "/" + c.file)) {
      if (r.cmdRadS < 0.2 - 1e-9 || r.cmdRadS > 1.0 + 1e-9) continue;
      const double f = simulateStraightSpeed(robot, maps, r.cmdRadS, true, seed++);
      const double b = simulateStraightSpeed(robot, maps, r.cmdRadS, false, seed++);
      char q[64];
      std::snprintf(q, sizeof q, "forward speed at %.2f rad/s", r.cmdRadS);
      const double rf0 = repeatability(r.cmdRadS, true), rb0 = repeatability(r.cmdRadS, false);
      const double tf = std::sqrt(0.01 + rf0 * rf0), tb = std::sqrt(0.01 + rb0 * rb0);
      g.rows.push_back(row(g.title, q, "cm/s", f, r.forwardCmS, tf * std::fabs(r.forwardCmS)));
      std::snprintf(q, sizeof q, "backward speed at %.2f rad/s", r.cmdRadS);
      g.rows.push_back(row(g.title, q, "cm/s", b, r.backwardCmS, tb * std::fabs(r.backwardCmS)));
      cx.push_back(r.cmdRadS);
      rf.push_back(r.forwardCmS);
      rb.push_back(r.backwardCmS);
      sf.push_back(f);
      sb.push_back(b);
    }
    if (!o.outDir.empty()) {
      SvgPlot p(std::string("Linear speed, heading held: ") + c.robot + " (simulated) vs " + c.file + " (real)",
                "command per wheel (rad/s)", "speed (cm/s)");
      PlotStyle a;
      a.color = "#1f77b4";
      p.addPoints("real forward", cx, rf, a);
      a.color = "#d62728";
      p.addPoints("real backward", cx, rb, a);
      PlotStyle s;
      s.color = "#08306b";
      p.addSeries("simulated forward", cx, sf, s);
      s.color = "#7f0000";
      p.addSeries("simulated backward", cx, sb, s);
      const std::string f = o.outDir + "/speed_" + c.robot + "_vs_" + stem(c.file) + ".svg";
      if (p.write(f)) g.plots.push_back(f);
    }
    out.push_back(g);
  }
  // How repeatable the real robot is: its second table run against the first, with the same
  // tolerance. The simulator cannot be expected to beat this.
  RowGroup rr;
  rr.title = "real run to run: linear_speed_2.csv vs linear_speed_1.csv (robot 2, table)";
  rr.provenance = "not counted: two real runs of the same robot on the same table ('sim' = linear_speed_2)";
  rr.counted = false;
  const std::vector<SpeedLogRow> a = loadSpeedLog(o.dataDir + "/linear_speed_1.csv"),
                                 b = loadSpeedLog(o.dataDir + "/linear_speed_2.csv");
  for (const SpeedLogRow& r : a) {
    if (r.cmdRadS < 0.2 - 1e-9 || r.cmdRadS > 1.0 + 1e-9) continue;
    for (const SpeedLogRow& q : b) {
      if (std::fabs(q.cmdRadS - r.cmdRadS) > 1e-6) continue;
      char t[64];
      std::snprintf(t, sizeof t, "forward speed at %.2f rad/s", r.cmdRadS);
      rr.rows.push_back(row(rr.title, t, "cm/s", q.forwardCmS, r.forwardCmS, 0.1 * std::fabs(r.forwardCmS)));
      std::snprintf(t, sizeof t, "backward speed at %.2f rad/s", r.cmdRadS);
      rr.rows.push_back(row(rr.title, t, "cm/s", q.backwardCmS, r.backwardCmS, 0.1 * std::fabs(r.backwardCmS)));
    }
  }
  out.push_back(rr);
  return out;
}

std::vector<RowGroup> gyroGroups(const FidelityOptions& o) {
  RowGroup g;
  g.title = "DMP yaw at rest vs gyro_static_drift_*.csv";
#ifdef EL_SIM_HAVE_GYRO_ROWS
  g.provenance =
      "partly circular: the DMP transient defaults were fitted to the mean of these three logs; each row is one "
      "robot (rows by the MPU6050 model, fidelity/gyro_rows.h)";
  g.rows = gyroFidelityRows(o.dataDir, o.outDir, &g.plots);
#else
  (void)o;
  g.provenance = "pending h4: extras/sim/fidelity/gyro_rows.h is not there yet";
  g.pending = true;
#endif
  return {g};
}

}  // namespace sim
