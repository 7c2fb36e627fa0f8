#pragma once
// Pictures of global beam importance as standalone SVG: a polar importance rose (one wedge per
// LiDAR beam at its direction, forward up, wedge area proportional to the mean |contribution|,
// shade by how often the beam was the decision's largest contribution) and a SHAP-style beeswarm
// (one row per important beam, one dot per decision at its contribution, coloured by the beam's
// value). Plain inputs (render/ knows nothing of explain/); every label is escaped.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace tpgx::render {

struct ImportanceChartInput {
  std::string title = "Beam importance";
  std::vector<std::string> labels;  // per beam, e.g. "b18 (fwd)"
  std::vector<double> mean_abs;     // per beam: mean |contribution| over the decisions
  std::vector<std::uint64_t> top;   // per beam: decisions where it contributed most
  std::uint64_t decisions = 0;
  // Per beam: (value, contribution) of decisions where it took part.
  std::vector<std::vector<std::pair<double, double>>> samples;
  // Beam i points 360 i / n degrees counter-clockwise from +x, +y forward (the drone's LiDAR);
  // false: inputs without directions, drawn as bars instead of a rose.
  bool polar = true;
  std::string value_label = "beam value (0: obstacle at the sensor, 1: nothing in range)";
  std::string contribution_label = "Shapley value of the path margin";
};

// The rose (or, without directions, bars of the largest means). Throws std::invalid_argument
// when the per-beam arrays differ in length or are empty.
std::string importance_rose_svg(const ImportanceChartInput& input, int size = 440);
// The beeswarm of the `rows` beams with the largest means (symmetric-log contribution axis).
std::string importance_beeswarm_svg(const ImportanceChartInput& input, std::size_t rows = 12,
                                    int width = 620);
// Both side by side in one document (what `plot importance` writes).
std::string importance_svg(const ImportanceChartInput& input);

}  // namespace tpgx::render
