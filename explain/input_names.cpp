#include "explain/input_names.hpp"

#include <cmath>

#include "core/util/json_config.hpp"

namespace tpgx::explain {

std::string InputNames::name(std::size_t input) const { return prefix + std::to_string(input); }

std::string InputNames::label(std::size_t input) const {
  if (input >= directions.size()) return name(input);
  return name(input) + " (" + directions[input] + ")";
}

InputNames lidar_input_names(std::size_t beams, bool previous_scan, std::size_t sector_minima) {
  static const char* const kCompass[] = {"right", "fwd-right", "fwd",  "fwd-left",
                                         "left",  "back-left", "back", "back-right"};
  // The nearest eighth of a turn to the direction of beam half_beams / 2 (a half beam for the
  // middle of an even sector), in integers so that beams on the axes land exactly on them.
  const auto compass = [beams](std::size_t half_beams) {
    return kCompass[(8 * half_beams + beams) / (2 * beams) % 8];
  };
  InputNames names;
  names.prefix = "b";
  for (std::size_t i = 0; i < beams; ++i) names.directions.emplace_back(compass(2 * i));
  if (previous_scan)
    for (std::size_t i = 0; i < beams; ++i)
      names.directions.push_back(names.directions[i] + ", previous scan");
  // A sector is named by the beams it takes the minimum of and the direction of its middle.
  const std::size_t width = sector_minima > 0 ? beams / sector_minima : 0;
  for (std::size_t k = 0; k < sector_minima; ++k) {
    const std::size_t first = k * width, last = first + width - 1;
    names.directions.push_back("min of b" + std::to_string(first) + "..b" + std::to_string(last) +
                               ", " + compass(first + last));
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
  const auto n = static_cast<std::size_t>(config.scan_size());
  return config.is_forest() ? lidar_input_names(n, config.previous_scan(),
                                                static_cast<std::size_t>(config.sector_minima()))
                            : corridor_input_names(n);
}

InputNames agent_input_names(const tpg::Agent& agent) {
  const auto inputs = static_cast<std::size_t>(agent.observation_size);
  const auto recorded = agent.provenance.find("environment");
  if (recorded != agent.provenance.end() && recorded->is_object()) {
    try {
      const env::EnvConfig config = env::env_config_from_json(*recorded, "provenance");
      if (static_cast<std::size_t>(config.observation_size()) == inputs)
        return env_input_names(config);
    } catch (const ConfigError&) {
      // A provenance this build cannot read names nothing: fall back to the LiDAR's names.
    }
  }
  return lidar_input_names(inputs);
}

InputNames generic_input_names() { return InputNames{}; }

}  // namespace tpgx::explain
