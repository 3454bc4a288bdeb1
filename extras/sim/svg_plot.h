// Dependency-free SVG plots for the simulator's figures: time series, response curves and robot
// paths (equal aspect), with axes, ticks, labels, a title and a legend. Host-only (C++17).
//   sim::SvgPlot p("Pivot sweep", "pulse (us)", "yaw rate (rad/s)");
//   p.addSeries("real", x, y);  p.addSeries("simulated", x2, y2, {"#d62728"});
//   p.write("build/sim/sweep.svg");
#ifndef ENCODERLESS_SIM_SVG_PLOT_H
#define ENCODERLESS_SIM_SVG_PLOT_H

#include <string>
#include <vector>

namespace sim {

struct PlotStyle {
  std::string color;       // "" = next colour of the palette
  double widthPx = 1.6;    // line width
  bool line = true;        // draw a polyline through the points
  bool markers = false;    // draw a dot at each point
  double markerPx = 2.5;   // dot radius
  bool dashed = false;
};

class SvgPlot {
 public:
  explicit SvgPlot(const std::string& title = "", const std::string& xLabel = "", const std::string& yLabel = "");

  void setSize(int widthPx, int heightPx);
  /// Fixed axis ranges (otherwise they fit the data with a margin).
  void setXRange(double lo, double hi);
  void setYRange(double lo, double hi);
  /// One unit on x is as long as one unit on y (paths, arenas).
  void setEqualAspect(bool on) { equal_ = on; }

  /// A curve or time series. Points with a NaN coordinate break the line.
  void addSeries(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                 const PlotStyle& style = PlotStyle());
  /// Dots only.
  void addPoints(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                 PlotStyle style = PlotStyle());
  /// A path in the plane; turns on the equal aspect.
  void addPath(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
               const PlotStyle& style = PlotStyle());
  /// A horizontal or vertical reference line (not in the legend when name is "").
  void addHLine(double y, const std::string& name = "", PlotStyle style = PlotStyle());
  void addVLine(double x, const std::string& name = "", PlotStyle style = PlotStyle());

  size_t seriesCount() const { return series_.size(); }
  /// The document.
  std::string svg() const;
  /// Writes the document (creating missing parent directories); false on failure.
  bool write(const std::string& path) const;

  /// "Nice" tick positions (1, 2, 5 x 10^n steps) covering [lo, hi], about `target` of them.
  static std::vector<double> ticks(double lo, double hi, int target = 6);

 private:
  struct Series {
    std::string name;
    std::vector<double> x, y;
    PlotStyle style;
  };
  std::string title_, xLabel_, yLabel_;
  int w_ = 720, h_ = 460;
  bool fixX_ = false, fixY_ = false, equal_ = false;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
  std::vector<Series> series_;
  std::vector<std::pair<double, Series>> hlines_, vlines_;
  int nextColour_ = 0;
  std::string pick(const std::string& c);
};

}  // namespace sim

#endif  // ENCODERLESS_SIM_SVG_PLOT_H
