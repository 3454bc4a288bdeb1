// `fidelity`: runs the simulated versions of the real GNBot experiments, compares each with the
// data (one row per comparison), writes SVG plots of simulated against real curves, and ends with
// "fidelity: N of M rows within tolerance"; exit status 0 only if all are.
//   fidelity [--data DIR] [--robots DIR] [--out DIR] [--seed N] [--only GROUPS] [--results] [--derive]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fidelity/derive.h"
#include "fidelity/rows.h"
#include "recorder.h"

namespace {

void usage() {
  std::printf(
      "usage: fidelity [--data DIR] [--robots DIR] [--out DIR] [--seed N] [--only GROUPS] [--results] [--derive]\n"
      "  --data DIR    real GNBot logs (default %s)\n"
      "  --robots DIR  robot files (default %s/robots)\n"
      "  --out DIR     SVG plots (default build/sim/fidelity; '' = none)\n"
      "  --seed N      noise seed (default 1)\n"
      "  --only GROUPS comma-separated subset of sweep,ir,speed,gyro (default all; the verdict then\n"
      "                covers only those)\n"
      "  --results     also print one 'RESULT PASS|FAIL fidelity:...' line per row (for test/run)\n"
      "  --derive      print the model parameters derived from the data, and exit\n",
      EL_SIM_GNBOT_DATA_DIR, EL_SIM_DIR);
}

std::string fmt(double v) {
  char b[32];
  const double a = v < 0 ? -v : v;
  std::snprintf(b, sizeof b, a >= 100 ? "%.1f" : (a >= 10 ? "%.2f" : "%.3f"), v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  sim::FidelityOptions o;
  o.dataDir = EL_SIM_GNBOT_DATA_DIR;
  o.robotsDir = std::string(EL_SIM_DIR) + "/robots";
  o.outDir = std::string(EL_SIM_DIR) + "/../../build/sim/fidelity";
  bool results = false, derive = false;
  std::string only = "sweep,ir,speed,gyro";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        usage();
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data") o.dataDir = next();
    else if (a == "--robots") o.robotsDir = next();
    else if (a == "--out") o.outDir = next();
    else if (a == "--seed") o.seed = uint32_t(std::strtoul(next().c_str(), nullptr, 10));
    else if (a == "--results") results = true;
    else if (a == "--only") only = "," + next() + ",";
    else if (a == "--derive") derive = true;
    else {
      usage();
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  if (derive) {
    const sim::Derivation d = sim::deriveFromData(o.dataDir, o.robotsDir);
    std::printf("%s", d.report().c_str());
    if (!d.ok) std::printf("derivation failed: %s\n", d.why.c_str());
    return d.ok ? 0 : 1;
  }
  if (!o.outDir.empty()) sim::makeDirs(o.outDir);

  std::vector<sim::RowGroup> groups;
  try {
    auto want = [&](const char* g) { return only.find(g) != std::string::npos; };
    if (want("sweep")) for (auto& g : sim::pivotSweepGroups(o)) groups.push_back(g);
    if (want("ir")) for (auto& g : sim::irGroups(o)) groups.push_back(g);
    if (want("speed")) for (auto& g : sim::straightSpeedGroups(o)) groups.push_back(g);
    if (want("gyro")) for (auto& g : sim::gyroGroups(o)) groups.push_back(g);
  } catch (const std::exception& e) {
    std::printf("fidelity: error: %s\n", e.what());
    std::printf("fidelity: 0 of 1 rows within tolerance\n");
    return 1;
  }

  int n = 0, m = 0;
  std::vector<std::string> plots;
  for (const sim::RowGroup& g : groups) {
    std::printf("\n== %s%s\n   %s\n", g.title.c_str(), g.counted ? "" : "  [information, not counted]",
                g.provenance.c_str());
    if (g.pending) {
      std::printf("   PENDING  (not yet run)\n");
      ++m;
      if (results) std::printf("RESULT FAIL fidelity:%s: pending (not yet run)\n", g.title.c_str());
    }
    for (const sim::FidelityRow& r : g.rows) {
      const bool ok = r.pass();
      if (g.counted) {
        ++m;
        n += ok;
      }
      // The part of the experiment's name that the group title does not already say.
      std::string sub = r.experiment;
      if (sub.compare(0, g.title.size(), g.title) == 0) sub = sub.size() > g.title.size() + 2 ? sub.substr(g.title.size() + 2) : "";
      std::printf("   %-4s  %-12s %-40s sim %9s  real %9s  tol %7s %s\n", g.counted ? (ok ? "PASS" : "FAIL") : (ok ? "ok" : "off"),
                  sub.c_str(), r.quantity.c_str(), fmt(r.simulated).c_str(), fmt(r.measured).c_str(),
                  fmt(r.tolerance).c_str(), r.unit.c_str());
      if (results && g.counted)
        std::printf("RESULT %s fidelity:%s%s%s: %s: sim %s real %s tol %s %s\n", ok ? "PASS" : "FAIL", g.title.c_str(),
                    sub.empty() ? "" : ", ", sub.c_str(), r.quantity.c_str(), fmt(r.simulated).c_str(),
                    fmt(r.measured).c_str(), fmt(r.tolerance).c_str(), r.unit.c_str());
    }
    for (const std::string& p : g.plots) plots.push_back(p);
  }
  if (!plots.empty()) {
    std::printf("\nplots:\n");
    for (const std::string& p : plots) std::printf("  %s\n", p.c_str());
  }
  std::printf("\nfidelity: %d of %d rows within tolerance\n", n, m);
  return n == m ? 0 : 1;
}
