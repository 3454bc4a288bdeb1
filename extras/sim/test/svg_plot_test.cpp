// The SVG writer: well-formed XML, the texts it was given (escaped), ticks, paths, legend.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "svg_plot.h"

using namespace sim;

namespace {

// A small XML well-formedness check: every element closes in order, attributes are quoted, no
// raw '<' or '&' in text. Returns "" when fine, else what is wrong.
std::string xmlProblem(const std::string& s) {
  std::vector<std::string> stack;
  size_t i = 0;
  if (s.compare(0, 5, "<?xml") == 0) i = s.find("?>") + 2;
  while (i < s.size()) {
    if (s[i] == '<') {
      const size_t e = s.find('>', i);
      if (e == std::string::npos) return "unterminated tag";
      std::string tag = s.substr(i + 1, e - i - 1);
      if (tag.empty()) return "empty tag";
      if (tag[0] == '/') {
        if (stack.empty() || stack.back() != tag.substr(1)) return "mismatched </" + tag.substr(1) + ">";
        stack.pop_back();
      } else {
        const bool selfClosing = tag.back() == '/';
        const std::string name = tag.substr(0, tag.find_first_of(" /"));
        size_t q = 0;
        for (char c : tag) q += c == '"';
        if (q % 2) return "unbalanced quotes in <" + name + ">";
        if (!selfClosing) stack.push_back(name);
      }
      i = e + 1;
    } else {
      if (s[i] == '&') {
        const size_t semi = s.find(';', i);
        const std::string ent = s.substr(i, semi - i + 1);
        if (ent != "&amp;" && ent != "&lt;" && ent != "&gt;" && ent != "&quot;") return "bad entity " + ent;
      }
      ++i;
    }
  }
  return stack.empty() ? "" : "unclosed <" + stack.back() + ">";
}

}  // namespace

TEST_CASE("a time-series plot is well-formed and carries its title, labels and legend") {
  SvgPlot p("Yaw <step> & response", "time (s)", "yaw (deg)");
  std::vector<double> t, y, y2;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(i * 0.05);
    y.push_back(45 * (1 - std::exp(-i * 0.05 / 0.4)));
    y2.push_back(i == 50 ? std::nan("") : 40.0);
  }
  p.addSeries("simulated", t, y);
  p.addSeries("target \"45\"", t, y2, PlotStyle{"#000000", 1.0, true, false, 2.5, true});
  p.addHLine(45, "goal");
  const std::string s = p.svg();
  CHECK(xmlProblem(s) == "");
  CHECK(s.find("Yaw &lt;step&gt; &amp; response") != std::string::npos);
  CHECK(s.find("time (s)") != std::string::npos);
  CHECK(s.find(">simulated</text>") != std::string::npos);
  CHECK(s.find("target &quot;45&quot;") != std::string::npos);
  CHECK(s.find(">goal</text>") != std::string::npos);
  CHECK(s.find("stroke-dasharray") != std::string::npos);
  // The NaN broke the second series into two polylines: 3 polylines in all.
  size_t n = 0;
  for (size_t k = s.find("<polyline"); k != std::string::npos; k = s.find("<polyline", k + 1)) ++n;
  CHECK(n == 3);
}

TEST_CASE("ticks are 1-2-5 steps covering the range") {
  const std::vector<double> t = SvgPlot::ticks(0, 9.3, 6);
  REQUIRE(t.size() >= 4);
  CHECK(t.front() == 0);
  CHECK(t[1] - t[0] == doctest::Approx(2));
  const std::vector<double> u = SvgPlot::ticks(-0.013, 0.041, 6);
  CHECK(u[1] - u[0] == doctest::Approx(0.01));
  CHECK(u.front() == doctest::Approx(-0.01));
  CHECK(SvgPlot::ticks(1, 1).empty());
}

TEST_CASE("a path plot (equal aspect, markers) writes a file") {
  SvgPlot p("Square", "x (cm)", "y (cm)");
  p.addPath("target", {0, 40, 40, 0, 0}, {0, 0, 40, 40, 0});
  p.addPoints("corners", {0, 40}, {0, 40});
  const std::string path = std::string(EL_OUT_DIR) + "/svg/square.svg";
  REQUIRE(p.write(path));
  std::ifstream f(path.c_str());
  std::stringstream ss;
  ss << f.rdbuf();
  CHECK(xmlProblem(ss.str()) == "");
  CHECK(ss.str().find("<circle") != std::string::npos);
  CHECK(p.seriesCount() == 2);
}
