#include "explain/input_names.hpp"

#include <cmath>

namespace tpgx::explain {

std::string InputNames::name(std::size_t input) const { return prefix + std::to_string(input); }

std::string InputNames::label(std::size_t input) const {
  if (input >= directions.size()) return name(input);
  return name(input) + " (" + directions[input] + ")";
}

InputNames lidar_input_names(std::size_t beams) {
  static const char* const kCompass[] = {"right", "fwd-right", "fwd",  "fwd-left",
                                         "left",  "back-left", "back", "back-right"};
  InputNames names;
  names.prefix = "b";
  for (std::size_t i = 0; i < beams; ++i) {
    // Eighths of a turn, in integers so that beams on the axes land exactly on them.
    const std::size_t sector = (16 * i + beams) / (2 * beams) % 8;
    names.directions.emplace_back(kCompass[sector]);
  }
  return names;
}

InputNames corridor_input_names(std::size_t beams) {
  static const char* const kHalfCompass[] = {"right", "fwd-right", "fwd", "fwd-left", "left"};
  InputNames names;
  names.prefix = "b";
  for (std::size_t i = 0; i < beams; ++i)
    names.directions.emplace_back(
        kHalfCompass[beams == 1 ? 2 : (8 * i + beams - 1) / (2 * (beams - 1))]);
  return names;
}

InputNames env_input_names(const env::EnvConfig& config) {
  const auto n = static_cast<std::size_t>(config.observation_size());
  return config.is_forest() ? lidar_input_names(n) : corridor_input_names(n);
}

InputNames generic_input_names() { return InputNames{}; }

}  // namespace tpgx::explain
