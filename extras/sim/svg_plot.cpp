#include "svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "recorder.h"

namespace sim {
namespace {

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string tickLabel(double v, double step) {
  char b[32];
  if (std::fabs(v) < step * 1e-6) v = 0;
  const int dec = step >= 1 ? 0 : int(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(b, sizeof b, "%.*f", dec, v);
  return b;
}

}  // namespace

SvgPlot::SvgPlot(const std::string& title, const std::string& xLabel, const std::string& yLabel)
    : title_(title), xLabel_(xLabel), yLabel_(yLabel) {}

void SvgPlot::setSize(int w, int h) {
  w_ = std::max(200, w);
  h_ = std::max(150, h);
}
void SvgPlot::setXRange(double lo, double hi) {
  fixX_ = hi > lo;
  x0_ = lo;
  x1_ = hi;
}
void SvgPlot::setYRange(double lo, double hi) {
  fixY_ = hi > lo;
  y0_ = lo;
  y1_ = hi;
}

std::string SvgPlot::pick(const std::string& c) {
  if (!c.empty()) return c;
  return kPalette[nextColour_++ % 10];
}

void SvgPlot::addSeries(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                        const PlotStyle& style) {
  Series s{name, x, y, style};
  s.x.resize(std::min(x.size(), y.size()));
  s.y.resize(s.x.size());
  s.style.color = pick(style.color);
  series_.push_back(s);
}

void SvgPlot::addPoints(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                        PlotStyle style) {
  style.line = false;
  style.markers = true;
  addSeries(name, x, y, style);
}

void SvgPlot::addPath(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                      const PlotStyle& style) {
  equal_ = true;
  addSeries(name, x, y, style);
}

void SvgPlot::addHLine(double y, const std::string& name, PlotStyle style) {
  style.color = style.color.empty() ? "#555555" : style.color;
  hlines_.push_back({y, Series{name, {}, {}, style}});
}
void SvgPlot::addVLine(double x, const std::string& name, PlotStyle style) {
  style.color = style.color.empty() ? "#555555" : style.color;
  vlines_.push_back({x, Series{name, {}, {}, style}});
}

std::vector<double> SvgPlot::ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / mag;
  const double step = (n < 1.5 ? 1 : n < 3 ? 2 : n < 7 ? 5 : 10) * mag;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) t.push_back(v);
  return t;
}

std::string SvgPlot::svg() const {
  // Data ranges.
  double xa = std::numeric_limits<double>::infinity(), xb = -xa, ya = xa, yb = -xa;
  for (const Series& s : series_)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xa = std::min(xa, s.x[i]);
      xb = std::max(xb, s.x[i]);
      ya = std::min(ya, s.y[i]);
      yb = std::max(yb, s.y[i]);
    }
  for (auto& h : hlines_) ya = std::min(ya, h.first), yb = std::max(yb, h.first);
  for (auto& v : vlines_) xa = std::min(xa, v.first), xb = std::max(xb, v.first);
  if (!(xb >= xa)) xa = 0, xb = 1;
  if (!(yb >= ya)) ya = 0, yb = 1;
  if (xb - xa < 1e-12) xa -= 0.5, xb += 0.5;
  if (yb - ya < 1e-12) ya -= 0.5, yb += 0.5;
  const double mx = 0.04 * (xb - xa), my = 0.06 * (yb - ya);
  double X0 = fixX_ ? x0_ : xa - mx, X1 = fixX_ ? x1_ : xb + mx;
  double Y0 = fixY_ ? y0_ : ya - my, Y1 = fixY_ ? y1_ : yb + my;

  const double left = 74, right = 18, top = title_.empty() ? 16 : 40, bottom = 52;
  const double pw = w_ - left - right, ph = h_ - top - bottom;
  if (equal_) {
    // Grow the range that is too short so one unit has the same length on both axes.
    const double sx = pw / (X1 - X0), sy = ph / (Y1 - Y0);
    if (sx > sy) {
      const double c = 0.5 * (X0 + X1), half = 0.5 * pw / sy;
      X0 = c - half;
      X1 = c + half;
    } else {
      const double c = 0.5 * (Y0 + Y1), half = 0.5 * ph / sx;
      Y0 = c - half;
      Y1 = c + half;
    }
  }
  auto px = [&](double x) { return left + (x - X0) / (X1 - X0) * pw; };
  auto py = [&](double y) { return top + ph - (y - Y0) / (Y1 - Y0) * ph; };

  std::string o;
  o += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(w_) + "\" height=\"" +
       std::to_string(h_) + "\" viewBox=\"0 0 " + std::to_string(w_) + " " + std::to_string(h_) +
       "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n";
  o += "<rect x=\"0\" y=\"0\" width=\"" + std::to_string(w_) + "\" height=\"" + std::to_string(h_) +
       "\" fill=\"white\"/>\n";
  if (!title_.empty())
    o += "<text x=\"" + num(left + pw / 2) + "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" + esc(title_) +
         "</text>\n";
  // Grid, ticks and tick labels.
  const std::vector<double> xt = ticks(X0, X1, equal_ ? 8 : 7), yt = ticks(Y0, Y1, 6);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  o += "<g stroke=\"#e6e6e6\" stroke-width=\"1\">\n";
  for (double t : xt) o += "<line x1=\"" + num(px(t)) + "\" y1=\"" + num(top) + "\" x2=\"" + num(px(t)) + "\" y2=\"" + num(top + ph) + "\"/>\n";
  for (double t : yt) o += "<line x1=\"" + num(left) + "\" y1=\"" + num(py(t)) + "\" x2=\"" + num(left + pw) + "\" y2=\"" + num(py(t)) + "\"/>\n";
  o += "</g>\n<g stroke=\"black\" stroke-width=\"1\">\n";
  for (double t : xt) o += "<line x1=\"" + num(px(t)) + "\" y1=\"" + num(top + ph) + "\" x2=\"" + num(px(t)) + "\" y2=\"" + num(top + ph + 5) + "\"/>\n";
  for (double t : yt) o += "<line x1=\"" + num(left - 5) + "\" y1=\"" + num(py(t)) + "\" x2=\"" + num(left) + "\" y2=\"" + num(py(t)) + "\"/>\n";
  o += "</g>\n<g fill=\"black\">\n";
  for (double t : xt) o += "<text x=\"" + num(px(t)) + "\" y=\"" + num(top + ph + 18) + "\" text-anchor=\"middle\">" + tickLabel(t, xs) + "</text>\n";
  for (double t : yt) o += "<text x=\"" + num(left - 8) + "\" y=\"" + num(py(t) + 4) + "\" text-anchor=\"end\">" + tickLabel(t, ys) + "</text>\n";
  o += "</g>\n";
  o += "<text x=\"" + num(left + pw / 2) + "\" y=\"" + num(h_ - 12.0) + "\" text-anchor=\"middle\">" + esc(xLabel_) + "</text>\n";
  o += "<text x=\"16\" y=\"" + num(top + ph / 2) + "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " + num(top + ph / 2) +
       ")\">" + esc(yLabel_) + "</text>\n";

  // Data, clipped to the plot area.
  o += "<defs><clipPath id=\"plotarea\"><rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(pw) +
       "\" height=\"" + num(ph) + "\"/></clipPath></defs>\n<g clip-path=\"url(#plotarea)\">\n";
  auto dash = [](const PlotStyle& s) { return s.dashed ? std::string(" stroke-dasharray=\"6 4\"") : std::string(); };
  for (auto& h : hlines_)
    o += "<line x1=\"" + num(left) + "\" y1=\"" + num(py(h.first)) + "\" x2=\"" + num(left + pw) + "\" y2=\"" + num(py(h.first)) +
         "\" stroke=\"" + h.second.style.color + "\" stroke-width=\"" + num(h.second.style.widthPx) + "\"" + dash(h.second.style) + "/>\n";
  for (auto& v : vlines_)
    o += "<line x1=\"" + num(px(v.first)) + "\" y1=\"" + num(top) + "\" x2=\"" + num(px(v.first)) + "\" y2=\"" + num(top + ph) +
         "\" stroke=\"" + v.second.style.color + "\" stroke-width=\"" + num(v.second.style.widthPx) + "\"" + dash(v.second.style) + "/>\n";
  for (const Series& s : series_) {
    if (s.style.line) {
      std::string pts;
      auto flush = [&]() {
        if (!pts.empty())
          o += "<polyline fill=\"none\" stroke=\"" + s.style.color + "\" stroke-width=\"" + num(s.style.widthPx) +
               "\" stroke-linejoin=\"round\"" + dash(s.style) + " points=\"" + pts + "\"/>\n";
        pts.clear();
      };
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
          flush();
          continue;
        }
        pts += (pts.empty() ? "" : " ") + num(px(s.x[i])) + "," + num(py(s.y[i]));
      }
      flush();
    }
    if (s.style.markers) {
      o += "<g fill=\"" + s.style.color + "\">\n";
      for (size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          o += "<circle cx=\"" + num(px(s.x[i])) + "\" cy=\"" + num(py(s.y[i])) + "\" r=\"" + num(s.style.markerPx) + "\"/>\n";
      o += "</g>\n";
    }
  }
  o += "</g>\n";
  o += "<rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(pw) + "\" height=\"" + num(ph) +
       "\" fill=\"none\" stroke=\"black\" stroke-width=\"1\"/>\n";

  // Legend (named series and reference lines), in the emptiest corner of the plot.
  std::vector<const Series*> named;
  for (const Series& s : series_)
    if (!s.name.empty()) named.push_back(&s);
  for (auto& h : hlines_)
    if (!h.second.name.empty()) named.push_back(&h.second);
  for (auto& v : vlines_)
    if (!v.second.name.empty()) named.push_back(&v.second);
  if (!named.empty()) {
    size_t longest = 0;
    for (auto* s : named) longest = std::max(longest, s->name.size());
    const double lw = 36 + 6.8 * double(longest), lh = 8 + 18.0 * double(named.size());
    // The corner whose box covers the fewest data points (top right on a tie).
    const double cx[4] = {left + pw - lw - 8, left + 8, left + pw - lw - 8, left + 8};
    const double cy[4] = {top + 8, top + 8, top + ph - lh - 8, top + ph - lh - 8};
    int bestCorner = 0;
    size_t bestCount = ~size_t(0);
    for (int k = 0; k < 4; ++k) {
      size_t count = 0;
      for (const Series& s : series_)
        for (size_t i = 0; i < s.x.size(); ++i) {
          const double X = px(s.x[i]), Y = py(s.y[i]);
          if (X >= cx[k] - 4 && X <= cx[k] + lw + 4 && Y >= cy[k] - 4 && Y <= cy[k] + lh + 4) ++count;
        }
      if (count < bestCount) bestCount = count, bestCorner = k;
    }
    const double lx = cx[bestCorner], ly = cy[bestCorner];
    o += "<g class=\"legend\">\n<rect x=\"" + num(lx) + "\" y=\"" + num(ly) + "\" width=\"" + num(lw) + "\" height=\"" + num(lh) +
         "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999999\"/>\n";
    for (size_t i = 0; i < named.size(); ++i) {
      const Series& s = *named[i];
      const double yy = ly + 14 + 18.0 * double(i);
      if (s.style.line || (!s.style.markers))
        o += "<line x1=\"" + num(lx + 6) + "\" y1=\"" + num(yy - 4) + "\" x2=\"" + num(lx + 28) + "\" y2=\"" + num(yy - 4) +
             "\" stroke=\"" + s.style.color + "\" stroke-width=\"" + num(std::max(2.0, s.style.widthPx)) + "\"" + dash(s.style) + "/>\n";
      if (s.style.markers)
        o += "<circle cx=\"" + num(lx + 17) + "\" cy=\"" + num(yy - 4) + "\" r=\"" + num(s.style.markerPx + 0.5) + "\" fill=\"" +
             s.style.color + "\"/>\n";
      o += "<text x=\"" + num(lx + 34) + "\" y=\"" + num(yy) + "\">" + esc(s.name) + "</text>\n";
    }
    o += "</g>\n";
  }
  o += "</svg>\n";
  return o;
}

bool SvgPlot::write(const std::string& path) const {
  const size_t slash = path.find_last_of('/');
  if (slash != std::string::npos && slash > 0) makeDirs(path.substr(0, slash));
  std::ofstream f(path.c_str());
  if (!f) return false;
  f << svg();
  return bool(f);
}

}  // namespace sim
