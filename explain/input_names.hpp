#pragma once
// How explanations name an agent's inputs: "b18" (LiDAR beam 18) with its direction ("fwd") in the
// drone forest, "x18" for observations of another environment, where nothing is known about them.
#include <cstddef>
#include <string>
#include <vector>

#include "core/env/env_config.hpp"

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
InputNames lidar_input_names(std::size_t beams);
// The corridor's beams: beam i points 180 i / (n - 1) degrees counter-clockwise from +x, from
// "right" through "fwd" to "left" (the nearest of five).
InputNames corridor_input_names(std::size_t beams);
// The names of an environment's inputs (the forest's LiDAR, the corridor's beams).
InputNames env_input_names(const env::EnvConfig& config);
// Inputs of an environment explain/ knows nothing about: "x0", "x1", ...
InputNames generic_input_names();

}  // namespace tpgx::explain
