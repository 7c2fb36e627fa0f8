#pragma once
// Line charts as standalone SVG (learning curves, accuracy against noise): the series, axes with
// round tick values, a legend. Plain inputs, no layout engine; the text of every label is escaped.
#include <string>
#include <utility>
#include <vector>

#include "render/colours.hpp"

namespace tpgx::render {

struct ChartSeries {
  std::string label;
  std::vector<std::pair<double, double>> points;  // (x, y), drawn in this order
  Rgba colour{0, 0, 0};
  bool dashed = false;
};

struct LineChart {
  std::string title, x_label, y_label;
  bool log_x = false;           // x on a log10 scale (every x must then be > 0)
  double y_min = 0, y_max = 1;  // the y range (values outside are clipped)
  bool y_percent = false;       // y ticks as percentages of 1
  std::vector<ChartSeries> series;
  int width = 760, height = 440;  // SVG size in pixels
};

// The chart's SVG document. Throws std::invalid_argument for an empty chart, a non-positive x
// on a log scale, or y_min >= y_max.
std::string line_chart_svg(const LineChart& chart);

// Distinct colours for up to eight series (then they repeat).
Rgba series_colour(std::size_t index);

}  // namespace tpgx::render
