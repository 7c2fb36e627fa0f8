#include "render/importance_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "render/colours.hpp"
#include "render/svg_text.hpp"

namespace tpgx::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr Rgba kWedgeLow{187, 222, 251};  // rarely the top beam
constexpr Rgba kWedgeHigh{13, 71, 161};   // often the top beam
constexpr Rgba kValueLow{198, 40, 40};    // value 0: an obstacle at the sensor
constexpr Rgba kValueHigh{21, 101, 192};  // value 1: nothing in range
constexpr Rgba kGrid{224, 224, 224};
constexpr Rgba kText{66, 66, 66};

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

void check(const ImportanceChartInput& in) {
  const std::size_t n = in.mean_abs.size();
  if (n == 0) throw std::invalid_argument("an importance chart needs at least one beam");
  if (in.labels.size() != n || in.top.size() != n || in.samples.size() != n)
    throw std::invalid_argument("an importance chart needs labels, tops and samples per beam");
}

// Beams by decreasing mean (ties: lower index first).
std::vector<std::size_t> ranked_beams(const ImportanceChartInput& in) {
  std::vector<std::size_t> order(in.mean_abs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return in.mean_abs[a] > in.mean_abs[b]; });
  return order;
}

std::string header(int width, int height) {
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  return s.str();
}

std::string share_text(std::uint64_t top, std::uint64_t decisions) {
  return std::to_string(top) + " of " + std::to_string(decisions) + " decisions";
}

// The rose, drawn in a size x size box.
std::string rose_body(const ImportanceChartInput& in, int size) {
  const std::size_t n = in.mean_abs.size();
  const double cx = size / 2.0, cy = size / 2.0 + 10, radius = size / 2.0 - 44;
  const double most = std::max(*std::max_element(in.mean_abs.begin(), in.mean_abs.end()), 1e-300);
  const std::uint64_t most_top =
      std::max<std::uint64_t>(1, *std::max_element(in.top.begin(), in.top.end()));
  std::ostringstream s;
  s << "<text x=\"" << cx << "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">"
    << xml_escape(in.title) << "</text>\n";
  // Rings at a quarter, half, three quarters and all of the largest mean (area scale: radius
  // grows with the square root).
  for (double f : {0.25, 0.5, 0.75, 1.0}) {
    const double r = radius * std::sqrt(f);
    s << "<circle cx=\"" << svg_number(cx) << "\" cy=\"" << svg_number(cy) << "\" r=\""
      << svg_number(r) << "\" fill=\"none\" stroke=\"" << hex_colour(kGrid) << "\"/>\n"
      << "<text x=\"" << svg_number(cx + 3) << "\" y=\"" << svg_number(cy - r - 2)
      << "\" fill=\"#757575\" font-size=\"9\">" << short_number(f * most) << "</text>\n";
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (in.mean_abs[i] <= 0) continue;
    const double r = radius * std::sqrt(in.mean_abs[i] / most);
    const double mid = 2 * kPi * static_cast<double>(i) / static_cast<double>(n);
    const double half = kPi / static_cast<double>(n);
    const double a0 = mid - half, a1 = mid + half;
    const double t = static_cast<double>(in.top[i]) / static_cast<double>(most_top);
    // Counter-clockwise from +x with y up: screen y is cy - r sin(a); sweep flag 0.
    s << "<path d=\"M " << svg_number(cx) << " " << svg_number(cy) << " L "
      << svg_number(cx + r * std::cos(a0)) << " " << svg_number(cy - r * std::sin(a0)) << " A "
      << svg_number(r) << " " << svg_number(r) << " 0 0 0 " << svg_number(cx + r * std::cos(a1))
      << " " << svg_number(cy - r * std::sin(a1)) << " Z\" fill=\""
      << hex_colour(mix(kWedgeLow, kWedgeHigh, t)) << "\" stroke=\"white\" stroke-width=\"0.5\">"
      << "<title>" << xml_escape(in.labels[i]) << ": mean |contribution| "
      << short_number(in.mean_abs[i]) << ", the largest in " << share_text(in.top[i], in.decisions)
      << "</title></path>\n";
  }
  static const char* const kCompass[] = {"right", "fwd", "left", "back"};
  for (int q = 0; q < 4; ++q) {
    const double a = q * kPi / 2, r = radius + 14;
    s << "<text x=\"" << svg_number(cx + r * std::cos(a)) << "\" y=\""
      << svg_number(cy - r * std::sin(a) + 4) << "\" text-anchor=\"middle\" fill=\""
      << hex_colour(kText) << "\">" << kCompass[q] << "</text>\n";
  }
  s << "<text x=\"" << cx << "\" y=\"" << size - 4
    << "\" text-anchor=\"middle\" fill=\"#757575\" font-size=\"10\">wedge area: mean "
       "|contribution|; darker: more often the largest</text>\n";
  return s.str();
}

// Bars of the largest means, for inputs without directions.
std::string bars_body(const ImportanceChartInput& in, int size) {
  const std::vector<std::size_t> order = ranked_beams(in);
  const std::size_t rows = std::min<std::size_t>(order.size(), 16);
  const double most = std::max(in.mean_abs[order[0]], 1e-300);
  const double left = 80, top = 34, row_h = (size - top - 24) / static_cast<double>(rows);
  const double bar_w = size - left - 60;
  std::ostringstream s;
  s << "<text x=\"" << size / 2 << "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">"
    << xml_escape(in.title) << "</text>\n";
  for (std::size_t k = 0; k < rows; ++k) {
    const std::size_t i = order[k];
    const double y = top + row_h * static_cast<double>(k);
    const double w = bar_w * in.mean_abs[i] / most;
    s << "<text x=\"" << left - 6 << "\" y=\"" << svg_number(y + row_h * 0.65)
      << "\" text-anchor=\"end\">" << xml_escape(in.labels[i]) << "</text>\n"
      << "<rect x=\"" << left << "\" y=\"" << svg_number(y + 2) << "\" width=\"" << svg_number(w)
      << "\" height=\"" << svg_number(std::max(row_h - 4, 1.0)) << "\" fill=\""
      << hex_colour(kWedgeHigh) << "\"><title>" << xml_escape(in.labels[i]) << ": the largest in "
      << share_text(in.top[i], in.decisions) << "</title></rect>\n"
      << "<text x=\"" << svg_number(left + w + 4) << "\" y=\"" << svg_number(y + row_h * 0.65)
      << "\" fill=\"#757575\">" << short_number(in.mean_abs[i]) << "</text>\n";
  }
  s << "<text x=\"" << size / 2 << "\" y=\"" << size - 4
    << "\" text-anchor=\"middle\" fill=\"#757575\" font-size=\"10\">mean |contribution| "
       "per decision</text>\n";
  return s.str();
}

// Symmetric log: linear near 0 (below `c`), logarithmic beyond, so that contributions of 1e-3
// and 1e6 (an infinite bid, clamped) fit one axis.
struct SymLog {
  double c = 1;
  double operator()(double x) const { return (x < 0 ? -1 : 1) * std::log10(1 + std::abs(x) / c); }
};

std::string beeswarm_body(const ImportanceChartInput& in, std::size_t rows, int width, int height) {
  const std::vector<std::size_t> order = ranked_beams(in);
  std::vector<std::size_t> shown;
  for (std::size_t i : order)
    if (shown.size() < rows && in.mean_abs[i] > 0) shown.push_back(i);
  std::vector<double> magnitudes;
  double lo = 0, hi = 0, vmin = 0, vmax = 1;
  bool first_value = true;
  for (std::size_t i : shown)
    for (const auto& [value, contribution] : in.samples[i]) {
      if (contribution != 0) magnitudes.push_back(std::abs(contribution));
      if (std::isfinite(value)) {
        vmin = first_value ? value : std::min(vmin, value);
        vmax = first_value ? value : std::max(vmax, value);
        first_value = false;
      }
    }
  if (!in.polar && vmax <= vmin) vmax = vmin + 1;
  if (in.polar) vmin = 0, vmax = 1;
  SymLog f;
  if (!magnitudes.empty()) {
    std::nth_element(magnitudes.begin(), magnitudes.begin() + magnitudes.size() / 2,
                     magnitudes.end());
    f.c = std::max(magnitudes[magnitudes.size() / 2] / 4, 1e-12);
  }
  for (std::size_t i : shown)
    for (const auto& sample : in.samples[i]) {
      lo = std::min(lo, f(sample.second));
      hi = std::max(hi, f(sample.second));
    }
  if (hi - lo < 1e-9) hi = lo + 1;
  const double left = 96, right = 18, top = 34, bottom = 56;
  const double plot_w = width - left - right;
  const double row_h =
      shown.empty() ? 24 : (height - top - bottom) / static_cast<double>(shown.size());
  const auto px = [&](double x) { return left + (f(x) - lo) / (hi - lo) * plot_w; };
  std::ostringstream s;
  s << "<text x=\"" << width / 2 << "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">"
    << "Contribution per decision</text>\n";
  // Zero line and ticks at 0 and +-c * 10^k.
  std::vector<double> ticks{0};
  for (int k = 0; k < 9; ++k) {
    const double t = f.c * std::pow(10.0, k);
    if (f(t) <= hi + 1e-9) ticks.push_back(t);
    if (f(-t) >= lo - 1e-9) ticks.push_back(-t);
  }
  const double axis_y = top + row_h * static_cast<double>(shown.size());
  for (double t : ticks) {
    const std::string x = svg_number(px(t));
    s << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << top << "\" y2=\"" << axis_y
      << "\" stroke=\"" << (t == 0 ? "#9e9e9e" : hex_colour(kGrid)) << "\"/>\n<text x=\"" << x
      << "\" y=\"" << svg_number(axis_y + 14) << "\" text-anchor=\"middle\" font-size=\"9\">"
      << short_number(t) << "</text>\n";
  }
  s << "<text x=\"" << svg_number(left + plot_w / 2) << "\" y=\"" << svg_number(axis_y + 30)
    << "\" text-anchor=\"middle\">" << xml_escape(in.contribution_label)
    << " (symmetric log scale)</text>\n";
  const double dot = std::clamp(row_h / 10, 1.4, 2.6);
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const std::size_t i = shown[k];
    const double mid = top + row_h * (static_cast<double>(k) + 0.5);
    s << "<text x=\"" << left - 8 << "\" y=\"" << svg_number(mid + 4) << "\" text-anchor=\"end\">"
      << xml_escape(in.labels[i]) << "</text>\n";
    // Dots in order of contribution, each at the free vertical offset nearest the row's middle.
    std::vector<std::pair<double, double>> samples = in.samples[i];
    std::stable_sort(samples.begin(), samples.end(),
                     [](const auto& a, const auto& b) { return a.second < b.second; });
    std::vector<std::pair<double, double>> placed;  // (x, y offset)
    const double max_offset = row_h / 2 - dot;
    for (const auto& [value, contribution] : samples) {
      const double x = px(contribution);
      double offset = 0;
      for (int attempt = 0;; ++attempt) {
        offset = (attempt % 2 ? 1 : -1) * dot * 2.1 * ((attempt + 1) / 2);
        if (std::abs(offset) > max_offset) {
          offset = 0;  // the row is full here: overlap in the middle
          break;
        }
        bool free = true;
        for (auto it = placed.rbegin(); it != placed.rend() && x - it->first < 2 * dot; ++it)
          if (std::abs(it->second - offset) < 2 * dot) {
            free = false;
            break;
          }
        if (free) break;
      }
      placed.emplace_back(x, offset);
      const double t =
          std::isfinite(value) ? std::clamp((value - vmin) / (vmax - vmin), 0.0, 1.0) : 1.0;
      s << "<circle cx=\"" << svg_number(x) << "\" cy=\"" << svg_number(mid + offset) << "\" r=\""
        << svg_number(dot) << "\" fill=\"" << hex_colour(mix(kValueLow, kValueHigh, t))
        << "\" fill-opacity=\"0.8\"/>\n";
    }
  }
  // The colour legend.
  const double ly = height - 14, lx = left;
  for (int k = 0; k < 20; ++k)
    s << "<rect x=\"" << svg_number(lx + 6 * k) << "\" y=\"" << svg_number(ly - 8)
      << "\" width=\"6\" height=\"8\" fill=\"" << hex_colour(mix(kValueLow, kValueHigh, k / 19.0))
      << "\"/>\n";
  s << "<text x=\"" << svg_number(lx + 126) << "\" y=\"" << svg_number(ly) << "\">"
    << xml_escape(in.value_label) << ": " << short_number(vmin) << " to " << short_number(vmax)
    << "</text>\n";
  return s.str();
}

int beeswarm_height(std::size_t rows) {
  return 34 + 56 + static_cast<int>(std::max<std::size_t>(rows, 1)) * 30;
}

}  // namespace

std::string importance_rose_svg(const ImportanceChartInput& in, int size) {
  check(in);
  return header(size, size) + (in.polar ? rose_body(in, size) : bars_body(in, size)) + "</svg>\n";
}

std::string importance_beeswarm_svg(const ImportanceChartInput& in, std::size_t rows, int width) {
  check(in);
  const std::size_t shown = std::min(rows, in.mean_abs.size());
  const int height = beeswarm_height(shown);
  return header(width, height) + beeswarm_body(in, rows, width, height) + "</svg>\n";
}

std::string importance_svg(const ImportanceChartInput& in) {
  check(in);
  const int rose = 440, swarm_w = 620;
  const std::size_t rows = std::min<std::size_t>(12, in.mean_abs.size());
  const int height = std::max(rose, beeswarm_height(rows));
  return header(rose + swarm_w, height) + "<g>\n" +
         (in.polar ? rose_body(in, rose) : bars_body(in, rose)) +
         "</g>\n<g transform=\"translate(" + std::to_string(rose) + ",0)\">\n" +
         beeswarm_body(in, rows, swarm_w, height) + "</g>\n</svg>\n";
}

}  // namespace tpgx::render
