#include "metrics.h"

#include <math.h>

#include <algorithm>
#include <set>

namespace mainjob {

double closureCm(const Path& p) {
  if (p.size() < 2) return 0;
  return hypot(p.back().x - p.front().x, p.back().y - p.front().y);
}

Circle fitCircle(const Path& p) {
  // Minimise sum (x^2 + y^2 + D x + E y + F)^2: a linear 3x3 system (Kasa).
  Circle c;
  if (p.size() < 10) return c;
  double mx = 0, my = 0;
  for (const PathPoint& q : p) mx += q.x, my += q.y;
  mx /= p.size();
  my /= p.size();
  double suu = 0, svv = 0, suv = 0, suuu = 0, svvv = 0, suvv = 0, svuu = 0;
  for (const PathPoint& q : p) {
    const double u = q.x - mx, v = q.y - my;
    suu += u * u, svv += v * v, suv += u * v;
    suuu += u * u * u, svvv += v * v * v, suvv += u * v * v, svuu += v * u * u;
  }
  const double a = 0.5 * (suuu + suvv), b = 0.5 * (svvv + svuu);
  const double det = suu * svv - suv * suv;
  if (fabs(det) < 1e-9) return c;
  const double uc = (a * svv - b * suv) / det, vc = (b * suu - a * suv) / det;
  const double r2 = uc * uc + vc * vc + (suu + svv) / p.size();
  c.cx = uc + mx;
  c.cy = vc + my;
  c.diameterCm = 2.0 * sqrt(r2);
  c.ok = true;
  return c;
}

LineError lineError(const Path& p, double lengthCm) {
  LineError e;
  if (p.size() < 2) return e;
  const double h = p.front().headingDeg * M_PI / 180.0;
  const double dx = p.back().x - p.front().x, dy = p.back().y - p.front().y;
  const double along = dx * cos(h) + dy * sin(h);
  const double across = -dx * sin(h) + dy * cos(h);
  e.alongCm = along - lengthCm;
  e.lateralCm = across;
  e.totalCm = hypot(e.alongCm, e.lateralCm);
  return e;
}

double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = std::min(x.size(), y.size());
  if (n < 2) return 0;
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= n;
  my /= n;
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < n; ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxx > 0 ? sxy / sxx : 0;
}

SearchQuality searchQuality(const Path& p, double arenaCm) {
  SearchQuality q;
  std::set<std::pair<int, int>> cells;
  std::vector<double> bends;
  size_t legStart = 0;
  auto closeLeg = [&](size_t end) {
    if (end <= legStart + 2) return;
    const PathPoint& a = p[legStart];
    const PathPoint& b = p[end];
    const double len = hypot(b.x - a.x, b.y - a.y);
    if (len < 30) return;
    double worst = 0;
    for (size_t i = legStart; i <= end; ++i) {
      const double d = fabs((b.x - a.x) * (a.y - p[i].y) - (a.x - p[i].x) * (b.y - a.y)) / len;
      worst = std::max(worst, d);
    }
    bends.push_back(worst / (len / 100.0));
  };
  for (size_t i = 0; i < p.size(); ++i) {
    cells.insert({int(floor((p[i].x + arenaCm / 2) / 20)), int(floor((p[i].y + arenaCm / 2) / 20))});
    if (i == 0) continue;
    q.pathM += hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y) / 100.0;
    const double dt = p[i].t - p[i - 1].t;
    const double rate = dt > 0 ? fabs(p[i].headingDeg - p[i - 1].headingDeg) / dt : 0;
    const double v = dt > 0 ? hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y) / dt : 0;
    // a leg ends where the robot spins in place (fast rotation, little travel)
    if (rate > 25 && v < 2.0) {
      closeLeg(i - 1);
      legStart = i;
    }
  }
  closeLeg(p.size() - 1);
  q.legs = int(bends.size());
  if (!bends.empty()) {
    std::sort(bends.begin(), bends.end());
    q.medianBendCmPerM = bends[bends.size() / 2];
  }
  const double n = (arenaCm / 20) * (arenaCm / 20);
  q.coverage = n > 0 ? cells.size() / n : 0;
  return q;
}

}  // namespace mainjob
