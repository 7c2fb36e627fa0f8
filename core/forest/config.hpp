#pragma once
// The drone-forest configuration: an immutable plain value (the "model" side, as MuJoCo's
// mjModel), read from the study's env_config.json field names. See docs/env-config-format.md.
#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>

namespace tpgx::forest {

struct Interval {
  double min, max;
  bool operator==(const Interval&) const = default;
};

// The TPG training score of an episode (ForestEnv::tpg_score). Evaluation never uses it: accuracy
// and distance are the study's metrics whatever the score.
enum class TpgScore {
  kStudy,     // the study's: -25 on collision, +100 on goal, else y - y_goal
  kProgress,  // +100 on goal, else y - y_goal, 5 less on collision: a crash near the goal
              // scores above a hover at the start (docs/env-config-format.md)
};

struct ForestConfig {
  int version = 1;
  double sim_step = 0.1;                   // s
  Interval x_lim{-10, 10}, y_lim{-2, 24};  // m; the area the UAV centre must stay in
  double y_static_limit = 24;  // == y_lim.max -> static forest; < y_lim.max -> dynamic rows above
  int n_trees = 50;            // static placement slots
  Interval tree_radius_lim{0.2, 0.75};  // m, radius drawn in [min, max)
  int n_lidar_beams = 72;
  double lidar_range = 3;                        // m
  double min_tree_spare_distance = 0.75;         // m between two trees' surfaces
  int max_spawn_attempts = 50;                   // tries per slot before it stays empty
  double max_speed = 1;                          // m/s, UAV
  double max_acceleration = 0.6;                 // m/s^2, UAV, per axis
  double drone_width = 0.2, drone_height = 0.4;  // m, body along x and y
  int nb_actions = 40, nb_directions = 4;
  double max_tree_speed = 1;              // m/s, moving trees' speed bound (our own field)
  int max_steps = 1200;                   // truncation (our own field)
  TpgScore tpg_score = TpgScore::kStudy;  // training score of TPG episodes (our own field)
  // Agents observe the scan before the current one too (our own field): one scan cannot show
  // how trees move. The observation is then [current scan, previous scan], 2 n_lidar_beams
  // values; at an episode's first step the previous scan repeats the first.
  bool previous_scan = false;
  // Sector minima (our own field): 0, or N dividing n_lidar_beams, the number of inputs appended
  // after the scan(s): input k of them is the smallest distance of beams [k n/N, (k+1) n/N) of
  // the current scan, so that one operand reads "how close is the nearest tree in this sector".
  // Derived from the same scan: no information an agent could not compute from the beams.
  int lidar_sector_minima = 0;

  double goal_y() const { return y_lim.max - 2; }
  bool is_dynamic() const { return y_static_limit < y_lim.max; }
  // Values an agent observes per step: the scan, the previous scan with previous_scan, then the
  // lidar_sector_minima sector minima.
  int scans_size() const { return previous_scan ? 2 * n_lidar_beams : n_lidar_beams; }
  int observation_size() const { return scans_size() + lidar_sector_minima; }
  bool operator==(const ForestConfig&) const = default;
};

// Reads and validates a config; `origin` (a file name) prefixes every error. Absent fields keep
// their defaults, except y_static_limit which defaults to y_lim.max (a static forest).
// Throws tpgx::ConfigError naming origin and field for a wrong type, range or unknown key.
ForestConfig forest_config_from_json(const nlohmann::json& json, const std::string& origin);
// load_json_file + forest_config_from_json. Throws tpgx::ConfigError (missing file included).
ForestConfig load_forest_config(const std::filesystem::path& path);
// Every field, so that forest_config_from_json(forest_config_to_json(c)) == c.
nlohmann::json forest_config_to_json(const ForestConfig& config);

}  // namespace tpgx::forest
