#include "robot_config.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "support/csv_table.h"

namespace sim {
namespace {

struct Line {
  std::string file;
  int line = 0;
  std::string key;
  std::vector<std::string> args;
  std::string baseDir;
};

[[noreturn]] void fail(const Line& l, const std::string& msg) {
  throw RobotFileError(l.file + ":" + std::to_string(l.line) + ": " + msg);
}

bool parseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

void needArgs(const Line& l, size_t lo, size_t hi) {
  if (l.args.size() < lo || l.args.size() > hi) {
    std::string want = lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
    fail(l, "'" + l.key + "' takes " + want + " value(s), got " + std::to_string(l.args.size()));
  }
}

double num(const Line& l, size_t i, double lo, double hi) {
  double v = 0;
  if (i >= l.args.size() || !parseDouble(l.args[i], &v))
    fail(l, "'" + l.key + "' expects a number, got '" + (i < l.args.size() ? l.args[i] : "") + "'");
  if (v < lo || v > hi) {
    std::ostringstream o;
    o << "'" << l.key << "' value " << v << " is outside [" << lo << ", " << hi << "]";
    fail(l, o.str());
  }
  return v;
}

double one(const Line& l, double lo, double hi) {
  needArgs(l, 1, 1);
  return num(l, 0, lo, hi);
}

long integer(const Line& l, size_t i, long lo, long hi) {
  const std::string s = i < l.args.size() ? l.args[i] : "";
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 0);  // accepts 0x68
  if (s.empty() || end != s.c_str() + s.size())
    fail(l, "'" + l.key + "' expects an integer, got '" + s + "'");
  if (v < lo || v > hi)
    fail(l, "'" + l.key + "' value " + s + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

long oneInt(const Line& l, long lo, long hi) {
  needArgs(l, 1, 1);
  return integer(l, 0, lo, hi);
}

bool flag(const Line& l) { return oneInt(l, 0, 1) != 0; }

std::string joinPath(const std::string& base, const std::string& p) {
  if (p.empty() || p[0] == '/' || base.empty()) return p;
  return base + "/" + p;
}

std::string dirOf(const std::string& path) {
  const size_t s = path.find_last_of('/');
  return s == std::string::npos ? std::string(".") : path.substr(0, s);
}

// A numeric column of a CSV table, checked (a typo in a data file must not become a silent 0).
std::vector<double> column(const Line& l, const encoderless::testsupport::CsvTable& t, const std::string& path,
                           const std::string& name, const std::vector<size_t>& rows) {
  const int c = t.column(name);
  if (c < 0) fail(l, "table '" + path + "' has no column '" + name + "'");
  std::vector<double> out;
  for (size_t r : rows) {
    double v = 0;
    if (!parseDouble(t.text(r, c), &v))
      fail(l, "table '" + path + "' row " + std::to_string(r + 1) + " column '" + name + "': not a number '" +
                  t.text(r, c) + "'");
    out.push_back(v);
  }
  return out;
}

void sortPairs(std::vector<double>& x, std::vector<double>& y) {
  std::vector<std::pair<double, double>> p;
  for (size_t i = 0; i < x.size(); ++i) p.emplace_back(x[i], y[i]);
  std::stable_sort(p.begin(), p.end(), [](const std::pair<double, double>& a, const std::pair<double, double>& b) {
    return a.first < b.first;
  });
  x.clear();
  y.clear();
  for (auto& q : p) {
    if (!x.empty() && q.first == x.back()) continue;  // duplicate abscissa: keep the first
    x.push_back(q.first);
    y.push_back(q.second);
  }
}

// servo.X.table FILE [PULSE_COL RATE_COL [COL=VALUE]]
void loadServoTable(const Line& l, ServoParams& s) {
  needArgs(l, 1, 4);
  if (l.args.size() == 2) fail(l, "'" + l.key + "' needs both a pulse and a rate column name");
  const std::string path = joinPath(l.baseDir, l.args[0]);
  encoderless::testsupport::CsvTable t(path);
  if (!t.ok()) fail(l, "cannot read table '" + path + "'");
  const std::string pc = l.args.size() >= 3 ? l.args[1] : "pulse_us";
  const std::string rc = l.args.size() >= 3 ? l.args[2] : "yaw_rate_rad_s";
  std::string fcol, fval;
  if (l.args.size() == 4) {
    const size_t eq = l.args[3].find('=');
    if (eq == std::string::npos) fail(l, "row filter must look like column=value, got '" + l.args[3] + "'");
    fcol = l.args[3].substr(0, eq);
    fval = l.args[3].substr(eq + 1);
    if (t.column(fcol) < 0) fail(l, "table '" + path + "' has no column '" + fcol + "'");
  }
  std::vector<size_t> rows;
  for (size_t r = 0; r < t.rows(); ++r)
    if (fcol.empty() || t.text(r, t.column(fcol)) == fval) rows.push_back(r);
  if (rows.size() < 2) fail(l, "table '" + path + "' has fewer than 2 matching rows");
  s.tablePulseUs = column(l, t, path, pc, rows);
  s.tableRate = column(l, t, path, rc, rows);
  sortPairs(s.tablePulseUs, s.tableRate);
  s.useTable = true;
  s.tableSource = l.args[0] + (fcol.empty() ? "" : " (" + fcol + "=" + fval + ")");
}

// ir.table FILE [DIST_COL VOLTS_COL] or [DIST_COL ADC_MIN_COL ADC_MAX_COL]
void loadIrTable(const Line& l, RobotConfig& c) {
  needArgs(l, 1, 4);
  const std::string path = joinPath(l.baseDir, l.args[0]);
  encoderless::testsupport::CsvTable t(path);
  if (!t.ok()) fail(l, "cannot read table '" + path + "'");
  std::vector<size_t> rows;
  for (size_t r = 0; r < t.rows(); ++r) rows.push_back(r);
  if (rows.size() < 2) fail(l, "table '" + path + "' has fewer than 2 rows");
  const std::string dc = l.args.size() >= 2 ? l.args[1] : "distance_cm";
  std::vector<double> d = column(l, t, path, dc, rows), v;
  if (l.args.size() == 3 || (l.args.size() < 3 && t.column("volts") >= 0)) {
    v = column(l, t, path, l.args.size() == 3 ? l.args[2] : "volts", rows);
  } else {
    const std::string a = l.args.size() == 4 ? l.args[2] : "adc_min";
    const std::string b = l.args.size() == 4 ? l.args[3] : "adc_max";
    std::vector<double> lo = column(l, t, path, a, rows), hi = column(l, t, path, b, rows);
    for (size_t i = 0; i < lo.size(); ++i) v.push_back(0.5 * (lo[i] + hi[i]) * c.ir.vrefV / 1024.0);
  }
  sortPairs(d, v);
  c.ir.tableCm = d;
  c.ir.tableV = v;
  c.ir.useTable = true;
  c.ir.tableSource = l.args[0];
}

using Handler = std::function<void(const Line&, RobotConfig&)>;

void servoKey(const Line& l, const std::string& sub, ServoParams& s) {
  if (sub == "table") {
    loadServoTable(l, s);
  } else if (sub == "units") {
    needArgs(l, 1, 1);
    const std::string& u = l.args[0];
    if (u == "pivot_rad_s") s.units = RateUnits::PivotRadS;
    else if (u == "wheel_rad_s") s.units = RateUnits::WheelRadS;
    else if (u == "rim_cm_s") s.units = RateUnits::RimCmS;
    else fail(l, "units must be pivot_rad_s, wheel_rad_s or rim_cm_s, got '" + u + "'");
  } else if (sub == "units_wheel_radius_cm") {
    s.unitsWheelRadiusCm = one(l, 0, 50);
  } else if (sub == "units_separation_cm") {
    s.unitsSeparationCm = one(l, 0, 200);
  } else if (sub == "table_zero_below") {
    s.tableZeroBelow = one(l, 0, 10);
  } else if (sub == "table_smooth_us") {
    s.tableSmoothUs = one(l, 0, 200);
  } else if (sub == "dead_band_us") {
    needArgs(l, 2, 2);
    s.deadLowUs = num(l, 0, 500, 2500);
    s.deadHighUs = num(l, 1, 500, 2500);
    if (s.deadHighUs < s.deadLowUs) fail(l, "dead band high edge is below the low edge");
    s.useTable = false;
  } else if (sub == "slope" || sub == "saturation") {
    needArgs(l, 1, 2);
    const double a = num(l, 0, 1e-6, 1e4);
    const double b = l.args.size() == 2 ? num(l, 1, 1e-6, 1e4) : a;
    if (sub == "slope") s.slopeLow = a, s.slopeHigh = b;
    else s.satLow = a, s.satHigh = b;
    s.useTable = false;
  } else if (sub == "shape") {
    needArgs(l, 1, 1);
    if (l.args[0] == "tanh") s.shape = ServoShape::Tanh;
    else if (l.args[0] == "linear") s.shape = ServoShape::Linear;
    else fail(l, "shape must be tanh or linear, got '" + l.args[0] + "'");
  } else if (sub == "gain") {
    s.gain = one(l, 0, 10);
  } else if (sub == "offset_us") {
    s.offsetUs = one(l, -500, 500);
  } else if (sub == "mount") {
    const long m = oneInt(l, -1, 1);
    if (m == 0) fail(l, "mount must be 1 or -1");
    s.mount = int(m);
  } else if (sub == "lag_ms") {
    s.lagMs = one(l, 0, 5000);
  } else if (sub == "frame_ms") {
    s.framePeriodMs = one(l, 1, 1000);
  } else if (sub == "frame_phase_ms") {
    s.framePhaseMs = one(l, 0, 1000);
  } else {
    fail(l, "unknown key '" + l.key + "'");
  }
}

const std::map<std::string, Handler>& handlers() {
  static const std::map<std::string, Handler> h = {
      {"name", [](const Line& l, RobotConfig& c) { needArgs(l, 1, 1); c.name = l.args[0]; }},
      {"seed", [](const Line& l, RobotConfig& c) { c.seed = uint32_t(oneInt(l, 0, 0x7fffffffL)); }},
      {"sim.step_us", [](const Line& l, RobotConfig& c) { c.stepUs = uint32_t(oneInt(l, 50, 20000)); }},
      {"wheel.radius_cm", [](const Line& l, RobotConfig& c) { c.leftWheelRadiusCm = c.rightWheelRadiusCm = one(l, 0.1, 50); }},
      {"wheel.left_radius_cm", [](const Line& l, RobotConfig& c) { c.leftWheelRadiusCm = one(l, 0.1, 50); }},
      {"wheel.right_radius_cm", [](const Line& l, RobotConfig& c) { c.rightWheelRadiusCm = one(l, 0.1, 50); }},
      {"wheel.separation_cm", [](const Line& l, RobotConfig& c) { c.separationCm = one(l, 0.5, 200); }},
      {"body.radius_cm", [](const Line& l, RobotConfig& c) { c.bodyRadiusCm = one(l, 0, 100); }},
      {"caster.x_cm", [](const Line& l, RobotConfig& c) { c.casterXCm = one(l, -100, 100); }},
      {"caster.flip_deg", [](const Line& l, RobotConfig& c) { c.casterFlipDeg = one(l, 0, 45); }},
      {"surface.name", [](const Line& l, RobotConfig& c) { needArgs(l, 1, 1); c.surface.name = l.args[0]; }},
      {"surface.speed_factor", [](const Line& l, RobotConfig& c) { c.surface.speedFactor = one(l, 0, 2); }},
      {"surface.forward_factor", [](const Line& l, RobotConfig& c) { c.surface.forwardFactor = one(l, 0, 2); }},
      {"surface.backward_factor", [](const Line& l, RobotConfig& c) { c.surface.backwardFactor = one(l, 0, 2); }},
      {"surface.slip", [](const Line& l, RobotConfig& c) { c.surface.slip = one(l, 0, 0.5); }},
      {"surface.slip_time_s", [](const Line& l, RobotConfig& c) { c.surface.slipTimeS = one(l, 0.001, 100); }},
      {"ir.model", [](const Line& l, RobotConfig& c) {
         needArgs(l, 1, 1);
         if (l.args[0] == "inverse") c.ir.useTable = false;
         else if (l.args[0] == "table") {
           if (c.ir.tableCm.empty()) fail(l, "ir.model table needs an ir.table line first");
           c.ir.useTable = true;
         } else fail(l, "ir.model must be inverse or table, got '" + l.args[0] + "'");
       }},
      {"ir.table", [](const Line& l, RobotConfig& c) { loadIrTable(l, c); }},
      {"ir.k_v_cm", [](const Line& l, RobotConfig& c) { c.ir.kVcm = one(l, 0.1, 1000); }},
      {"ir.c_v", [](const Line& l, RobotConfig& c) { c.ir.cV = one(l, -5, 5); }},
      {"ir.peak_v", [](const Line& l, RobotConfig& c) { c.ir.peakV = one(l, 0, 5.5); }},
      {"ir.peak_cm", [](const Line& l, RobotConfig& c) { c.ir.peakCm = one(l, 0.1, 50); }},
      {"ir.contact_v", [](const Line& l, RobotConfig& c) { c.ir.contactV = one(l, 0, 5.5); }},
      {"ir.far_cm", [](const Line& l, RobotConfig& c) { c.ir.farCm = one(l, 1, 1000); }},
      {"ir.tail_v", [](const Line& l, RobotConfig& c) { c.ir.tailV = one(l, -1, 5.5); }},
      {"ir.noise_v", [](const Line& l, RobotConfig& c) { c.ir.noiseV = one(l, 0, 2); }},
      {"ir.period_ms", [](const Line& l, RobotConfig& c) { c.ir.periodMs = one(l, 1, 1000); }},
      {"ir.period_spread_ms", [](const Line& l, RobotConfig& c) { c.ir.periodSpreadMs = one(l, 0, 100); }},
      {"ir.period_jitter_ms", [](const Line& l, RobotConfig& c) { c.ir.periodJitterMs = one(l, 0, 100); }},
      {"ir.max_incidence_deg", [](const Line& l, RobotConfig& c) { c.ir.maxIncidenceDeg = one(l, 0, 90); }},
      {"ir.incidence_error", [](const Line& l, RobotConfig& c) { c.ir.incidenceError = one(l, -1, 1); }},
      {"ir.mount_x_cm", [](const Line& l, RobotConfig& c) { c.ir.mountXCm = one(l, -100, 100); }},
      {"ir.mount_y_cm", [](const Line& l, RobotConfig& c) { c.ir.mountYCm = one(l, -100, 100); }},
      {"ir.mount_angle_deg", [](const Line& l, RobotConfig& c) { c.ir.mountAngleDeg = one(l, -360, 360); }},
      {"ir.max_range_cm", [](const Line& l, RobotConfig& c) { c.ir.maxRangeCm = one(l, 1, 100000); }},
      {"adc.vref_v", [](const Line& l, RobotConfig& c) { c.ir.vrefV = one(l, 0.5, 10); }},
      {"adc.noise_counts", [](const Line& l, RobotConfig& c) { c.ir.adcNoiseCounts = one(l, 0, 100); }},
      {"gyro.enabled", [](const Line& l, RobotConfig& c) { c.gyroEnabled = flag(l); }},
      {"gyro.address", [](const Line& l, RobotConfig& c) { c.gyro.address = uint8_t(oneInt(l, 0, 127)); }},
      {"gyro.who_am_i", [](const Line& l, RobotConfig& c) { c.gyro.whoAmI = uint8_t(oneInt(l, 0, 255)); }},
      {"gyro.bias_dps", [](const Line& l, RobotConfig& c) {
         needArgs(l, 3, 3);
         for (size_t i = 0; i < 3; ++i) c.gyro.biasDps[i] = num(l, i, -250, 250);
       }},
      {"gyro.bias_drift_dps_per_sqrt_s", [](const Line& l, RobotConfig& c) { c.gyro.biasDriftDpsPerSqrtS = one(l, 0, 10); }},
      {"gyro.noise_density_dps_per_sqrt_hz", [](const Line& l, RobotConfig& c) { c.gyro.noiseDensityDpsPerSqrtHz = one(l, 0, 10); }},
      {"gyro.sensitivity_error", [](const Line& l, RobotConfig& c) { c.gyro.sensitivityError = one(l, -0.5, 0.5); }},
      {"gyro.clock_error", [](const Line& l, RobotConfig& c) { c.gyro.clockError = one(l, -0.1, 0.1); }},
      {"gyro.random_phase", [](const Line& l, RobotConfig& c) { c.gyro.randomPhase = flag(l); }},
      {"gyro.accel_noise_g", [](const Line& l, RobotConfig& c) { c.gyro.accelNoiseG = one(l, 0, 1); }},
      {"gyro.dmp_transient", [](const Line& l, RobotConfig& c) { c.gyro.dmpTransient = flag(l); }},
      {"gyro.dmp_initial_error_dps", [](const Line& l, RobotConfig& c) { c.gyro.dmpInitialErrorDps = one(l, -100, 100); }},
      {"gyro.dmp_settle_start_s", [](const Line& l, RobotConfig& c) { c.gyro.dmpSettleStartS = one(l, 0, 600); }},
      {"gyro.dmp_residual_dpm", [](const Line& l, RobotConfig& c) { c.gyro.dmpResidualDpm = one(l, -100, 100); }},
      {"pins.left_servo", [](const Line& l, RobotConfig& c) { c.pins.leftServo = uint8_t(oneInt(l, 0, 69)); }},
      {"pins.right_servo", [](const Line& l, RobotConfig& c) { c.pins.rightServo = uint8_t(oneInt(l, 0, 69)); }},
      {"pins.ir_channel", [](const Line& l, RobotConfig& c) { c.pins.irChannel = uint8_t(oneInt(l, 0, 15)); }},
      {"pins.button", [](const Line& l, RobotConfig& c) { c.pins.button = uint8_t(oneInt(l, 0, 69)); }},
      {"start.x_cm", [](const Line& l, RobotConfig& c) { c.startXCm = one(l, -1e5, 1e5); }},
      {"start.y_cm", [](const Line& l, RobotConfig& c) { c.startYCm = one(l, -1e5, 1e5); }},
      {"start.heading_deg", [](const Line& l, RobotConfig& c) { c.startHeadingDeg = one(l, -1e5, 1e5); }},
  };
  return h;
}

std::vector<std::string> splitWords(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

}  // namespace

void parseRobotText(const std::string& text, const std::string& name, const std::string& baseDir,
                    RobotConfig& cfg, int depth) {
  std::istringstream in(text);
  std::string raw;
  int n = 0;
  while (std::getline(in, raw)) {
    ++n;
    const size_t hash = raw.find('#');
    if (hash != std::string::npos) raw.erase(hash);
    std::vector<std::string> w = splitWords(raw);
    if (w.empty()) continue;
    Line l;
    l.file = name;
    l.line = n;
    l.key = w[0];
    l.args.assign(w.begin() + 1, w.end());
    l.baseDir = baseDir;
    if (l.key == "include") {
      needArgs(l, 1, 1);
      if (depth >= 8) fail(l, "includes nested too deeply (a loop?)");
      const std::string path = joinPath(baseDir, l.args[0]);
      std::ifstream f(path.c_str());
      if (!f) fail(l, "cannot open included file '" + path + "'");
      std::stringstream ss;
      ss << f.rdbuf();
      parseRobotText(ss.str(), path, dirOf(path), cfg, depth + 1);
      continue;
    }
    static const char* const kSides[] = {"servo.left.", "servo.right.", "servo.both."};
    bool done = false;
    for (int s = 0; s < 3 && !done; ++s) {
      const std::string p = kSides[s];
      if (l.key.compare(0, p.size(), p) != 0) continue;
      const std::string sub = l.key.substr(p.size());
      if (s != 1) servoKey(l, sub, cfg.left);
      if (s != 0) servoKey(l, sub, cfg.right);
      done = true;
    }
    if (done) continue;
    auto it = handlers().find(l.key);
    if (it == handlers().end()) fail(l, "unknown key '" + l.key + "'");
    it->second(l, cfg);
  }
}

RobotConfig loadRobotFile(const std::string& path) {
  std::ifstream f(path.c_str());
  if (!f) throw RobotFileError(path + ": cannot open robot file");
  std::stringstream ss;
  ss << f.rdbuf();
  RobotConfig c;
  c.sourcePath = path;
  parseRobotText(ss.str(), path, dirOf(path), c);
  return c;
}

std::string describe(const RobotConfig& c) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(3);
  o << "robot " << c.name << (c.sourcePath.empty() ? "" : " (" + c.sourcePath + ")") << "\n";
  o << "  wheels: left r " << c.leftWheelRadiusCm << " cm, right r " << c.rightWheelRadiusCm
    << " cm, separation " << c.separationCm << " cm; step " << c.stepUs << " us\n";
  for (int s = 0; s < 2; ++s) {
    const ServoParams& p = s == 0 ? c.left : c.right;
    o << "  servo " << (s == 0 ? "left " : "right") << ": ";
    if (p.useTable) o << "table " << p.tableSource << " (" << p.tablePulseUs.size() << " points)";
    else o << "dead band " << p.deadLowUs << "-" << p.deadHighUs << " us, slope " << p.slopeLow << "/" << p.slopeHigh
           << ", saturation " << p.satLow << "/" << p.satHigh;
    o << ", mount " << p.mount << ", lag " << p.lagMs << " ms\n";
  }
  o << "  surface " << c.surface.name << ": speed x" << c.surface.speedFactor << ", forward x"
    << c.surface.forwardFactor << ", backward x" << c.surface.backwardFactor << ", slip " << c.surface.slip << "\n";
  o << "  ir: ";
  if (c.ir.useTable) o << "table " << c.ir.tableSource;
  else o << "K " << c.ir.kVcm << " V*cm, C " << c.ir.cV << " V";
  o << ", noise " << c.ir.noiseV << " V, period " << c.ir.periodMs << " ms\n";
  o << "  gyro: " << (c.gyroEnabled ? "on" : "off") << ", bias " << c.gyro.biasDps[0] << "/" << c.gyro.biasDps[1]
    << "/" << c.gyro.biasDps[2] << " dps, noise " << c.gyro.noiseDensityDpsPerSqrtHz << " dps/sqrtHz\n";
  o << "  pins: left servo " << int(c.pins.leftServo) << ", right servo " << int(c.pins.rightServo) << ", IR A"
    << int(c.pins.irChannel) << ", button " << int(c.pins.button) << ", gyro 0x" << std::hex << int(c.gyro.address)
    << "\n";
  return o.str();
}

}  // namespace sim
