#pragma once
// Minimal SVG line charts for the CLI's plots (no plotting library in Debian's C++ world worth a dependency):
// a grid of panels, each with titled axes, "nice" ticks, polylines with a legend, point markers and
// horizontal reference lines.
#include <string>
#include <vector>

namespace rds::cli {

struct PlotSeries {
  std::string label;  // "" → not in the legend
  std::vector<double> x, y;
  std::string color = "#1f77b4";
  bool dashed = false;
};

struct PlotMarker {
  double x = 0, y = 0;
  std::string label;
};

struct PlotPanel {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotMarker> markers;
  std::vector<double> hlines;  // dashed grey reference lines (e.g. ±1 = the limit)
  bool equal_aspect = false;   // same scale on both axes (paths in space)
};

// The figure as SVG text: panels left to right, `columns` per row.
std::string svg_figure(const std::string& title, const std::vector<PlotPanel>& panels, int columns = 2);

// A colour per index from a fixed qualitative palette.
const char* plot_color(int index);

}  // namespace rds::cli
