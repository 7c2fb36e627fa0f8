#include "render/line_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "render/svg_text.hpp"

namespace tpgx::render {
namespace {

// Round tick values (1, 2 or 5 times a power of ten) covering [lo, hi], about `count` of them.
std::vector<double> linear_ticks(double lo, double hi, int count) {
  const double raw = (hi - lo) / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw) {
      step = m * power;
      break;
    }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}

std::string tick_label(double x, bool log_scale, bool percent) {
  char buf[32];
  if (percent) {
    std::snprintf(buf, sizeof buf, "%g%%", 100 * x);
  } else if (log_scale && x >= 1e6) {
    std::snprintf(buf, sizeof buf, "%gM", x / 1e6);
  } else if (log_scale && x >= 1e3) {
    std::snprintf(buf, sizeof buf, "%gk", x / 1e3);
  } else {
    std::snprintf(buf, sizeof buf, "%g", x);
  }
  return buf;
}

}  // namespace

Rgba series_colour(std::size_t index) {
  static const Rgba kColours[] = {{21, 101, 192}, {198, 40, 40}, {46, 125, 50}, {239, 108, 0},
                                  {123, 31, 162}, {0, 131, 143}, {93, 64, 55},  {97, 97, 97}};
  return kColours[index % 8];
}

std::string line_chart_svg(const LineChart& c) {
  if (c.series.empty()) throw std::invalid_argument("a line chart needs at least one series");
  if (!(c.y_min < c.y_max)) throw std::invalid_argument("a line chart needs y_min < y_max");
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  for (const ChartSeries& s : c.series)
    for (const auto& [x, y] : s.points) {
      if (c.log_x && !(x > 0))
        throw std::invalid_argument("series '" + s.label + "': x must be > 0 on a log scale");
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
    }
  if (!std::isfinite(x_lo)) throw std::invalid_argument("a line chart needs at least one point");
  auto fx = [&](double x) { return c.log_x ? std::log10(x) : x; };
  double lo = fx(x_lo), hi = fx(x_hi);
  if (c.log_x) {
    lo = std::floor(lo);
    hi = std::ceil(hi);
  }
  if (hi <= lo) hi = lo + 1;
  const double left = 70, right = 20, top = 40, bottom = 60;
  const double legend_h = 18.0 * static_cast<double>(c.series.size());
  const double plot_w = c.width - left - right, plot_h = c.height - top - bottom;
  auto px = [&](double x) { return left + (fx(x) - lo) / (hi - lo) * plot_w; };
  auto py = [&](double y) {
    const double t = (std::clamp(y, c.y_min, c.y_max) - c.y_min) / (c.y_max - c.y_min);
    return top + (1 - t) * plot_h;
  };

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << c.width << "\" height=\""
      << c.height << "\" viewBox=\"0 0 " << c.width << " " << c.height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << c.width / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
      << xml_escape(c.title) << "</text>\n";
  // Grid and ticks.
  for (double t : linear_ticks(c.y_min, c.y_max, 5)) {
    const std::string y = svg_number(py(t));
    svg << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << y << "\" y2=\""
        << y << "\" stroke=\"#e0e0e0\"/>\n<text x=\"" << left - 6 << "\" y=\"" << y
        << "\" dy=\"4\" text-anchor=\"end\">" << tick_label(t, false, c.y_percent) << "</text>\n";
  }
  std::vector<double> x_ticks;
  if (c.log_x) {
    for (double e = lo; e <= hi + 1e-9; e += 1) x_ticks.push_back(std::pow(10.0, e));
  } else {
    x_ticks = linear_ticks(lo, hi, 6);
  }
  for (double t : x_ticks) {
    const std::string x = svg_number(px(t));
    svg << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << top << "\" y2=\"" << top + plot_h
        << "\" stroke=\"#e0e0e0\"/>\n<text x=\"" << x << "\" y=\"" << top + plot_h + 18
        << "\" text-anchor=\"middle\">" << tick_label(t, c.log_x, false) << "</text>\n";
  }
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\""
      << plot_h << "\" fill=\"none\" stroke=\"#424242\"/>\n"
      << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << c.height - 18
      << "\" text-anchor=\"middle\">" << xml_escape(c.x_label) << "</text>\n"
      << "<text transform=\"translate(18," << top + plot_h / 2
      << ") rotate(-90)\" text-anchor=\"middle\">" << xml_escape(c.y_label) << "</text>\n";
  // Series, then the legend in the lower right corner.
  for (const ChartSeries& s : c.series) {
    svg << "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" << hex_colour(s.colour) << "\""
        << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
    for (const auto& [x, y] : s.points) svg << svg_number(px(x)) << "," << svg_number(py(y)) << " ";
    svg << "\"><title>" << xml_escape(s.label) << "</title></polyline>\n";
  }
  const double lx = left + plot_w - 250, ly = top + plot_h - legend_h - 8;
  svg << "<rect x=\"" << lx - 8 << "\" y=\"" << ly - 6 << "\" width=\"252\" height=\""
      << legend_h + 6 << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#bdbdbd\"/>\n";
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    const ChartSeries& s = c.series[i];
    const double y = ly + 18.0 * static_cast<double>(i) + 6;
    svg << "<line x1=\"" << lx << "\" x2=\"" << lx + 24 << "\" y1=\"" << y << "\" y2=\"" << y
        << "\" stroke-width=\"2\" stroke=\"" << hex_colour(s.colour) << "\""
        << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n<text x=\"" << lx + 30 << "\" y=\""
        << y << "\" dy=\"4\">" << xml_escape(s.label) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace tpgx::render
