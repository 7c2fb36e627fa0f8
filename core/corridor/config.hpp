#pragma once
// The corridor: a second, small environment beside the drone forest (docs/corridor-format.md).
// An agent walks up a straight corridor between two walls, past a few round pillars, with a fan
// of a few distance beams as its only input and a handful of headings as its actions. Small
// enough to train in seconds, so that tests prove every command works through the environment
// seam (core/env) and not through forest types. An immutable plain value, as ForestConfig.
#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>

namespace tpgx::corridor {

struct CorridorConfig {
  int version = 1;
  double width = 3;            // m, walls at x = -width / 2 and x = +width / 2
  double length = 12;          // m, the goal line: the episode succeeds at y >= length
  int n_pillars = 3;           // pillars evenly spaced in y, at a random x each
  double pillar_radius = 0.4;  // m
  double agent_radius = 0.15;  // m
  int n_beams = 7;             // evenly spread from right (+x) through forward (+y) to left (-x)
  double beam_range = 4;       // m; an observation is distance / beam_range, in [0, 1]
  int nb_actions = 5;          // headings evenly spread from right through forward to left
  double step_length = 0.5;    // m moved per step
  double sim_step = 0.5;       // s per step (time and velocity in traces)
  int max_steps = 60;          // truncation

  bool operator==(const CorridorConfig&) const = default;
};

// The value of the "kind" field that names a corridor config.
inline constexpr const char* kCorridorKind = "corridor";

// Reads and validates a config (with "kind": "corridor"); `origin` prefixes every error.
// Throws tpgx::ConfigError naming origin and field.
CorridorConfig corridor_config_from_json(const nlohmann::json& json, const std::string& origin);
// Every field and the kind, so that corridor_config_from_json(corridor_config_to_json(c)) == c.
nlohmann::json corridor_config_to_json(const CorridorConfig& config);

// The heading of action `a`, radians counter-clockwise from +x (0: right, pi / 2: forward).
double action_heading(const CorridorConfig& config, int action);
// "fwd", "left 45 deg", "right 90 deg". Throws std::out_of_range outside [0, nb_actions).
std::string action_label(const CorridorConfig& config, int action);

}  // namespace tpgx::corridor
