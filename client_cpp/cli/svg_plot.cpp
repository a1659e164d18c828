#include "client_cpp/cli/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace rds::cli {
namespace {

constexpr double kW = 520, kH = 340;                                // panel size [px]
constexpr double kLeft = 70, kRight = 20, kTop = 34, kBottom = 46;  // margins inside a panel

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void settle() {  // never empty, never zero-width
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-12 * std::max(1.0, std::fabs(hi))) lo -= 0.5, hi += 0.5;
  }
};

// Tick step 1, 2 or 5 × 10^k giving about 5 ticks.
double nice_step(double span) {
  const double raw = span / 5, mag = std::pow(10, std::floor(std::log10(raw))), f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", std::fabs(v) < 1e-12 ? 0.0 : v);
  return b;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s)  // (control characters are not XML: a model name with one must not break the plot)
    o += c == '<'                               ? "&lt;"
         : c == '>'                             ? "&gt;"
         : c == '&'                             ? "&amp;"
         : static_cast<unsigned char>(c) < 0x20 ? std::string("?")
                                                : std::string(1, c);
  return o;
}

void draw_panel(std::ostringstream& svg, const PlotPanel& p, double ox, double oy) {
  Range xr, yr;
  for (const PlotSeries& s : p.series) {
    for (double v : s.x) xr.add(v);
    for (double v : s.y) yr.add(v);
  }
  for (const PlotMarker& m : p.markers) xr.add(m.x), yr.add(m.y);
  for (double h : p.hlines) yr.add(h);
  xr.settle();
  yr.settle();
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  if (p.equal_aspect) {  // widen the tighter range so one unit is as long on both axes
    const double sx = (xr.hi - xr.lo) / pw, sy = (yr.hi - yr.lo) / ph, s = std::max(sx, sy);
    const double cx = (xr.lo + xr.hi) / 2, cy = (yr.lo + yr.hi) / 2;
    xr = {cx - s * pw / 2, cx + s * pw / 2};
    yr = {cy - s * ph / 2, cy + s * ph / 2};
  } else {
    const double pad = 0.04 * (yr.hi - yr.lo);
    yr.lo -= pad, yr.hi += pad;
  }
  auto X = [&](double v) { return ox + kLeft + (v - xr.lo) / (xr.hi - xr.lo) * pw; };
  auto Y = [&](double v) { return oy + kTop + (yr.hi - v) / (yr.hi - yr.lo) * ph; };
  svg << "<rect x='" << ox + kLeft << "' y='" << oy + kTop << "' width='" << pw << "' height='" << ph
      << "' fill='white' stroke='#444'/>\n";
  svg << "<text x='" << ox + kW / 2 << "' y='" << oy + 20 << "' text-anchor='middle' font-weight='bold'>"
      << escape(p.title) << "</text>\n";
  for (int axis = 0; axis < 2; ++axis) {  // ticks and grid
    const Range& r = axis == 0 ? xr : yr;
    const double step = nice_step(r.hi - r.lo);
    for (double v = std::ceil(r.lo / step) * step; v <= r.hi + 1e-9 * step; v += step) {
      if (axis == 0)
        svg << "<line x1='" << X(v) << "' x2='" << X(v) << "' y1='" << oy + kTop << "' y2='" << oy + kTop + ph
            << "' stroke='#eee'/><text x='" << X(v) << "' y='" << oy + kTop + ph + 16
            << "' text-anchor='middle'>" << num(v) << "</text>\n";
      else
        svg << "<line x1='" << ox + kLeft << "' x2='" << ox + kLeft + pw << "' y1='" << Y(v) << "' y2='"
            << Y(v) << "' stroke='#eee'/><text x='" << ox + kLeft - 6 << "' y='" << Y(v) + 4
            << "' text-anchor='end'>" << num(v) << "</text>\n";
    }
  }
  svg << "<text x='" << ox + kLeft + pw / 2 << "' y='" << oy + kH - 8 << "' text-anchor='middle'>"
      << escape(p.x_label) << "</text>\n";
  svg << "<text transform='translate(" << ox + 16 << "," << oy + kTop + ph / 2
      << ") rotate(-90)' text-anchor='middle'>" << escape(p.y_label) << "</text>\n";
  for (double h : p.hlines)
    svg << "<line x1='" << ox + kLeft << "' x2='" << ox + kLeft + pw << "' y1='" << Y(h) << "' y2='" << Y(h)
        << "' stroke='#999' stroke-dasharray='6,4'/>\n";
  int legend = 0;
  for (const PlotSeries& s : p.series) {
    svg << "<polyline fill='none' stroke='" << s.color << "' stroke-width='1.5'"
        << (s.dashed ? " stroke-dasharray='5,3'" : "") << " points='";
    for (size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k) svg << X(s.x[k]) << "," << Y(s.y[k]) << " ";
    svg << "'/>\n";
    if (s.label.empty()) continue;
    const double ly = oy + kTop + 14 + 15 * legend++;
    svg << "<line x1='" << ox + kLeft + pw - 110 << "' x2='" << ox + kLeft + pw - 90 << "' y1='" << ly - 4
        << "' y2='" << ly - 4 << "' stroke='" << s.color << "' stroke-width='2'/><text x='"
        << ox + kLeft + pw - 86 << "' y='" << ly << "'>" << escape(s.label) << "</text>\n";
  }
  for (const PlotMarker& m : p.markers)
    svg << "<circle cx='" << X(m.x) << "' cy='" << Y(m.y)
        << "' r='3.5' fill='none' stroke='#d62728'/><text x='" << X(m.x) + 5 << "' y='" << Y(m.y) - 5
        << "' fill='#d62728'>" << escape(m.label) << "</text>\n";
}

}  // namespace

const char* plot_color(int index) {
  static const char* const palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                        "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return palette[index % 10];
}

std::string svg_figure(const std::string& title, const std::vector<PlotPanel>& panels, int columns) {
  const int rows = static_cast<int>((panels.size() + columns - 1) / columns);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kW * columns << "' height='" << kH * rows + 30
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='#fafafa'/>\n"
      << "<text x='10' y='20' font-size='15' font-weight='bold'>" << escape(title) << "</text>\n";
  for (size_t i = 0; i < panels.size(); ++i)
    draw_panel(svg, panels[i], kW * static_cast<double>(i % columns),
               30 + kH * static_cast<double>(i / columns));
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace rds::cli
