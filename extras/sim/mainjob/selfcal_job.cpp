// The main job's core: examples/SelfCalibrate, unchanged, on a virtual robot placed in front of a
// wall; it calibrates itself, then an operator script types the thesis's evaluation into its
// Serial (squares of 10-40 cm, circles, a line back and forth for 5 minutes, squares, circles and
// lines at 2-10 cm/s, wall-bounce in a 4 m x 4 m arena) while the true path is recorded. Writes
// every path as CSV, the figures as SVG, DIR/summary.csv, and prints the metrics next to the
// thesis's. With --population N it calibrates N randomised robots instead (see population.cpp).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <string>
#include <vector>

#include "jobs.h"
#include "metrics.h"
#include "recorder.h"
#include "session.h"
#include "svg_plot.h"

namespace mainjob {

namespace {

const double kSizes[] = {10, 20, 30, 40};
const double kSpeeds[] = {2, 4, 6, 8, 10};

std::string fmt(const char* f, double v) {
  char b[64];
  snprintf(b, sizeof b, f, v);
  return b;
}

void writePath(const std::string& file, const Path& p) {
  FILE* f = fopen(file.c_str(), "w");
  if (!f) return;
  fprintf(f, "t_s,x_cm,y_cm,heading_deg\n");
  for (const PathPoint& q : p) fprintf(f, "%.3f,%.3f,%.3f,%.3f\n", q.t, q.x, q.y, q.headingDeg);
  fclose(f);
}

Path readPath(const std::string& file) {
  Path p;
  FILE* f = fopen(file.c_str(), "r");
  if (!f) return p;
  char line[256];
  if (!fgets(line, sizeof line, f)) {
    fclose(f);
    return p;
  }
  PathPoint q;
  while (fscanf(f, "%lf,%lf,%lf,%lf", &q.t, &q.x, &q.y, &q.headingDeg) == 4) p.push_back(q);
  fclose(f);
  return p;
}

// Path relative to its start, rotated so the robot starts heading along +x (the thesis aligned
// each trial the same way).
void aligned(const Path& p, std::vector<double>& x, std::vector<double>& y) {
  x.clear();
  y.clear();
  if (p.empty()) return;
  const double h = p.front().headingDeg * M_PI / 180.0;
  for (const PathPoint& q : p) {
    const double dx = q.x - p.front().x, dy = q.y - p.front().y;
    x.push_back(dx * cos(h) + dy * sin(h));
    y.push_back(-dx * sin(h) + dy * cos(h));
  }
}

void plotPaths(const std::string& file, const std::string& title, const Session& s,
               const std::vector<std::string>& names, const std::vector<std::string>& labels) {
  sim::SvgPlot plot(title, "x (cm)", "y (cm)");
  for (size_t i = 0; i < names.size(); ++i) {
    std::vector<double> x, y;
    aligned(s.path(names[i]), x, y);
    plot.addPath(labels[i], x, y);
  }
  plot.write(file);
}

}  // namespace

int selfCalibrationJob(const JobOptions& o) {
  const sim::RobotConfig cfg = sim::loadRobotFile(o.robotFile);
  Session s(cfg, o.seed);
  s.board().setEchoSerial(o.echo);
  if (!o.eepromFile.empty()) s.board().loadEeprom(o.eepromFile);
  s.wallAhead(o.startCm);
  if (o.startAngleDeg != 0) {  // turned away from the wall's normal
    sim::Pose p = s.world().pose();
    p.headingRad = o.startAngleDeg * M_PI / 180.0;
    s.world().setPose(p);
  }
  const char* mode = o.thesisMode ? "thesis" : "default";
  fprintf(stderr, "[main job] robot %s, %s calibration, seed %u, wall %.0f cm ahead\n", cfg.name.c_str(), mode,
          o.seed, o.startCm);

  // --- calibration ---
  int outcome = -1;
  double calibrationS = NAN;
  s.add(s.waitForAny({"calibration saved", "calibration failed", "gyro:"}, &outcome, 400));
  s.add(s.act([&](Session& ss) {
    fprintf(stderr, "[main job] %s (%.1f s simulated)\n", ss.lastLine().c_str(), ss.nowS());
  }));
  s.add(s.waitFor("calibration: ", 30));
  s.add(s.act([&](Session& ss) {
    const char* p = strstr(ss.lastLine().c_str(), "calibration: ");
    if (p) calibrationS = atof(p + strlen("calibration: "));
  }));
  s.add(s.waitFor("ready:", 30));

  // --- the evaluation, each trial on an open floor from the origin ---
  auto trial = [&](const std::string& name, const std::string& command) {
    s.add(s.act([name](Session& ss) {
      ss.world().clearWalls();
      ss.placeAt(0, 0);
      ss.startRecording(name);
    }));
    s.add(s.send(command));
    s.add(s.waitFor("done:", 900));
    s.add(s.pause(0.5));  // the wheels spin down
    s.add(s.act([name](Session& ss) {
      ss.stopRecording();
      fprintf(stderr, "[main job] %s done at %.0f s simulated\n", name.c_str(), ss.nowS());
    }));
  };
  if (!o.calibrateOnly) {
    s.add(s.send("v 5"));
    for (double d : kSizes) trial("square_" + fmt("%.0f", d), "s " + fmt("%.0f", d));
    for (double d : kSizes) trial("circle_" + fmt("%.0f", d), "c " + fmt("%.0f", d));
    // a line back and forth for about 5 minutes at 5 cm/s (the thesis's yaw-drift experiment, its
    // Figure "cumulative yaw error": the target yaw alternates between 0 and 180 deg, so the robot
    // turns back the way it came and a gyro-scale error does not pile up turn after turn)
    s.add(s.act([](Session& ss) {
      ss.world().clearWalls();
      ss.placeAt(0, 0);
      ss.startRecording("drift");
    }));
    for (int i = 0; i < o.driftCycles; ++i) {
      s.add(s.send("l 50"));
      s.add(s.waitFor("done:", 120));
      s.add(s.send(i % 2 ? "t -180" : "t 180"));
      s.add(s.waitFor("done:", 120));
    }
    s.add(s.pause(0.5));
    s.add(s.act([](Session& ss) { ss.stopRecording(); }));
    for (double v : kSpeeds) {
      s.add(s.send("v " + fmt("%.0f", v)));
      trial("speed_square_" + fmt("%.0f", v), "s 30");
      trial("speed_circle_" + fmt("%.0f", v), "c 30");
      trial("speed_line_" + fmt("%.0f", v), "l 100");
    }
    // wall-bounce in a 4 m x 4 m arena
    s.add(s.send("v 5"));
    s.add(s.act([](Session& ss) {
      ss.world().clearWalls();
      ss.world().addArena(-200, -200, 200, 200);
      ss.placeAt(0, 0);
      ss.startRecording("wallbounce");
    }));
    s.add(s.send("w"));
    s.add(s.pause(o.wallBounceS));
    s.add(s.send("x"));
    s.add(s.pause(1.0));
    s.add(s.act([](Session& ss) { ss.stopRecording(); }));
  }
  const bool finished = s.run(o.calibrateOnly ? 400 : 6000);
  const bool calibrated = outcome == 0;
  // Saved back (jobs.h): the stored calibration shows what the robot learned.
  if (!o.eepromFile.empty()) s.board().saveEeprom(o.eepromFile);
  if (!finished) fprintf(stderr, "[main job] stopped early: %s\n", s.why().c_str());

  // --- metrics ---
  Summary sum;
  sum.add("calibration_ok", calibrated ? 1 : 0);
  sum.add("calibration_time_s", calibrationS);
  if (!o.calibrateOnly && finished) {
    double sq = 0, ci = 0;
    for (double d : kSizes) {
      const double closure = closureCm(s.path("square_" + fmt("%.0f", d)));
      sum.add("square_" + fmt("%.0f", d) + "_closure_cm", closure);
      sq = fmax(sq, closure / (d / 100.0));
      const Circle c = fitCircle(s.path("circle_" + fmt("%.0f", d)));
      sum.add("circle_" + fmt("%.0f", d) + "_diameter_cm", c.diameterCm);
      ci = fmax(ci, fabs(c.diameterCm - d) / (d / 100.0));
    }
    // The thesis: the largest square's deviation from its start corner, scaled to a metre of side.
    sum.add("square_drift_cm_per_m", closureCm(s.path("square_40")) / 0.40);
    sum.add("square_drift_cm_per_m_worst_size", sq);
    sum.add("circle_error_cm_per_m", ci);
    double l26 = 0, l610 = 0, s26 = 0, s610 = 0;
    for (double v : kSpeeds) {
      const LineError e = lineError(s.path("speed_line_" + fmt("%.0f", v)), 100);
      sum.add("line_" + fmt("%.0f", v) + "_cm_s_error_cm", e.totalCm);
      const double sqv = closureCm(s.path("speed_square_" + fmt("%.0f", v))) / 0.30;
      const Circle c = fitCircle(s.path("speed_circle_" + fmt("%.0f", v)));
      sum.add("square_30_at_" + fmt("%.0f", v) + "_cm_s_drift_cm_per_m", sqv);
      sum.add("circle_30_at_" + fmt("%.0f", v) + "_cm_s_error_cm_per_m", fabs(c.diameterCm - 30) / 0.30);
      if (v <= 6) l26 = fmax(l26, e.totalCm), s26 = fmax(s26, sqv);
      if (v >= 6) l610 = fmax(l610, e.totalCm), s610 = fmax(s610, sqv);
    }
    sum.add("line_drift_cm_per_m_2_6", l26);
    sum.add("line_drift_cm_per_m_6_10", l610);
    sum.add("square_drift_cm_per_m_2_6", s26);
    sum.add("square_drift_cm_per_m_6_10", s610);
    // yaw drift: the true heading against the commanded one (turns of 180 deg) over time
    const Path& drift = s.path("drift");
    std::vector<double> t, err;
    if (!drift.empty()) {
      for (const PathPoint& q : drift) {
        const double turns = round((q.headingDeg - drift.front().headingDeg) / 180.0);
        t.push_back((q.t - drift.front().t) / 60.0);
        err.push_back(q.headingDeg - drift.front().headingDeg - 180.0 * turns);
      }
      // only the straight parts: where the robot is not turning (error small)
      std::vector<double> ts, es;
      for (size_t i = 0; i < t.size(); ++i)
        if (fabs(err[i]) < 20) ts.push_back(t[i]), es.push_back(err[i]);
      sum.add("yaw_drift_deg_per_min", fabs(slope(ts, es)));
      // What the alternating turns cancel: the heading error on the way back against the way out
      // is what one 180 deg turn adds (a gyro-scale error of s gives 180 s deg).
      double sum2[2] = {0, 0};
      size_t n2[2] = {0, 0};
      for (size_t i = 0; i < t.size(); ++i)
        if (fabs(err[i]) < 20) {
          const int leg = int(fabs(round((drift[i].headingDeg - drift.front().headingDeg) / 180.0))) % 2;
          sum2[leg] += err[i], ++n2[leg];
        }
      if (n2[0] > 0 && n2[1] > 0) sum.add("turn_error_deg_per_180", fabs(sum2[1] / n2[1] - sum2[0] / n2[0]));
      sum.add("drift_duration_s", drift.back().t - drift.front().t);
      sim::SvgPlot pe("Heading error on the line back and forth (truth - commanded)", "time (min)", "error (deg)");
      pe.addPoints("heading error", ts, es);
      pe.write(o.outDir + "/drift_heading_error.svg");
    }
    const SearchQuality wb = searchQuality(s.path("wallbounce"), 400);
    sum.add("wallbounce_leg_bend_cm_per_m", wb.medianBendCmPerM);
    sum.add("wallbounce_coverage", wb.coverage);
    sum.add("wallbounce_legs", wb.legs);
    const Path open = readPath(o.outDir + "/wallbounce_openloop.csv");
    if (!open.empty()) {
      const SearchQuality ow = searchQuality(open, 400);
      sum.add("openloop_wallbounce_leg_bend_cm_per_m", ow.medianBendCmPerM);
      sum.add("openloop_wallbounce_coverage", ow.coverage);
    }

    // --- files ---
    for (const auto& kv : s.paths()) writePath(o.outDir + "/path_" + kv.first + ".csv", kv.second);
    std::vector<std::string> sqn, sql, cin, cil, vsn, vsl, vcn, vcl;
    for (double d : kSizes) {
      sqn.push_back("square_" + fmt("%.0f", d));
      sql.push_back(fmt("%.0f cm", d));
      cin.push_back("circle_" + fmt("%.0f", d));
      cil.push_back(fmt("D %.0f cm", d));
    }
    for (double v : kSpeeds) {
      vsn.push_back("speed_square_" + fmt("%.0f", v));
      vsl.push_back(fmt("%.0f cm/s", v));
      vcn.push_back("speed_circle_" + fmt("%.0f", v));
      vcl.push_back(fmt("%.0f cm/s", v));
    }
    plotPaths(o.outDir + "/squares.svg", "Squares of 10-40 cm (true paths, aligned at the start)", s, sqn, sql);
    plotPaths(o.outDir + "/circles.svg", "Circles of 10-40 cm diameter", s, cin, cil);
    plotPaths(o.outDir + "/squares_by_speed.svg", "30 cm squares at 2-10 cm/s", s, vsn, vsl);
    plotPaths(o.outDir + "/circles_by_speed.svg", "30 cm circles at 2-10 cm/s", s, vcn, vcl);
    plotPaths(o.outDir + "/drift_path.svg", "Line back and forth, 5 cm/s", s, {"drift"}, {"path"});
    sim::SvgPlot wbp("Wall-bounce search in a 4 m x 4 m arena", "x (cm)", "y (cm)");
    std::vector<double> ax = {-200, 200, 200, -200, -200}, ay = {-200, -200, 200, 200, -200};
    wbp.addPath("arena", ax, ay, sim::PlotStyle{"#555555"});
    auto xy = [](const Path& p, std::vector<double>& x, std::vector<double>& y) {
      for (const PathPoint& q : p) x.push_back(q.x), y.push_back(q.y);
    };
    std::vector<double> wx, wy, ox, oy;
    xy(s.path("wallbounce"), wx, wy);
    wbp.addPath("self-calibrated (this library)", wx, wy);
    if (!open.empty()) {
      xy(open, ox, oy);
      wbp.addPath("original open-loop controller", ox, oy);
    }
    wbp.write(o.outDir + "/wallbounce.svg");
  }
  sum.write(o.outDir + "/summary.csv");
  printTable(sum, mode);
  return calibrated && finished ? 0 : 1;
}

}  // namespace mainjob
