#pragma once
// How explanations name an agent's inputs: "b18" (LiDAR beam 18) with its direction ("fwd") in the
// drone forest, "x18" for observations of another environment, where nothing is known about them.
#include <cstddef>
#include <string>
#include <vector>

#include "core/env/env_config.hpp"
#include "core/tpg/agent.hpp"

namespace tpgx::explain {

struct InputNames {
  std::string prefix = "x";             // an input's name is prefix + index
  std::vector<std::string> directions;  // per input (empty: none known)

  std::string name(std::size_t input) const;  // "b18"
  // "b18 (fwd)" when the direction is known, else the name.
  std::string label(std::size_t input) const;
  bool has_directions() const { return !directions.empty(); }
};

// The drone forest's LiDAR: beam i points 360 i / n degrees counter-clockwise from +x (right),
// +y is forward; the direction is the nearest of eight: "right", "fwd-right", "fwd", "fwd-left",
// "left", "back-left", "back", "back-right".
// With `previous_scan` (ForestConfig::previous_scan) inputs beams..2 beams - 1 are the previous
// scan's beams 0..beams - 1: "b90 (fwd, previous scan)" for beam 18 of 72.
// With `sector_minima` N (ForestConfig::lidar_sector_minima) the N inputs after the scans are
// the minima of beams [k n / N, (k + 1) n / N): "b72 (min of b0..b5, right)" for 12 of 72.
InputNames lidar_input_names(std::size_t beams, bool previous_scan = false,
                             std::size_t sector_minima = 0);
// The corridor's beams: beam i points 180 i / (n - 1) degrees counter-clockwise from +x, from
// "right" through "fwd" to "left" (the nearest of five).
InputNames corridor_input_names(std::size_t beams);
// The names of an environment's inputs (the forest's LiDAR, the corridor's beams).
InputNames env_input_names(const env::EnvConfig& config);
// The names of an agent's inputs from the environment its provenance records, else the LiDAR's
// for its observation size (agents made before provenance held an environment).
InputNames agent_input_names(const tpg::Agent& agent);
// Inputs of an environment explain/ knows nothing about: "x0", "x1", ...
InputNames generic_input_names();

}  // namespace tpgx::explain
