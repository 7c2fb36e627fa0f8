#pragma once
// The environment seam's model side: the immutable config of one task, a drone forest or a
// corridor, as one value. Everything above core (explain, webview, cli, python) stores and passes
// an EnvConfig, asks it what every task has (observation size, actions and their labels, the
// range of a reading, the goal) and reaches the concrete config only where a feature is one
// environment's own (the forest's trajectory picture and what-if rollouts). docs/architecture.md.
#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>
#include <variant>

#include "core/corridor/config.hpp"
#include "core/forest/config.hpp"

namespace tpgx::env {

enum class EnvKind : std::uint8_t { kForest, kCorridor };
// "forest", "corridor": the value of an env config's "kind" field.
const char* kind_name(EnvKind kind);

class EnvConfig {
 public:
  EnvConfig() = default;                                             // the study's forest
  EnvConfig(const forest::ForestConfig& forest) : value_(forest) {}  // NOLINT: implicit on purpose
  EnvConfig(const corridor::CorridorConfig& corridor)                // NOLINT
      : value_(corridor) {}

  EnvKind kind() const { return static_cast<EnvKind>(value_.index()); }
  bool is_forest() const { return kind() == EnvKind::kForest; }
  // The concrete configs; null when the task is of the other kind.
  const forest::ForestConfig* forest() const { return std::get_if<forest::ForestConfig>(&value_); }
  const corridor::CorridorConfig* corridor() const {
    return std::get_if<corridor::CorridorConfig>(&value_);
  }
  // The forest's config; throws tpgx::ConfigError saying that `what` needs a drone forest.
  const forest::ForestConfig& require_forest(const std::string& what) const;

  // Values an agent reads: scan_size(), twice with previous_scan(), plus sector_minima().
  int observation_size() const;
  int scan_size() const;  // readings of one scan: LiDAR beams, corridor beams
  // The forest's previous_scan (the observation holds two scans); false for the corridor.
  bool previous_scan() const;
  // The forest's lidar_sector_minima (inputs after the scans); 0 for the corridor.
  int sector_minima() const;
  // What observation_size() counts, for messages: "72 LiDAR beams (n_lidar_beams)",
  // "144 inputs (72 LiDAR beams (n_lidar_beams) and the previous scan's)", "5 beams (n_beams)".
  std::string observation_description() const;
  int nb_actions() const;
  int max_steps() const;
  double reading_range() const;  // metres: an observation is reading / range
  double goal_progress() const;  // the progress (y) at which an episode reaches the goal
  // "fwd 0.6 m/s" (forest), "left 45 deg" (corridor). Throws std::out_of_range for a bad id.
  std::string action_label(int action) const;

  // Calls f(const forest::ForestConfig&) or f(const corridor::CorridorConfig&).
  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), value_);
  }

  bool operator==(const EnvConfig&) const = default;

 private:
  std::variant<forest::ForestConfig, corridor::CorridorConfig> value_;
};

// Reads a config of the kind its "kind" field names: absent or "forest" is a forest config (so
// every forest config written before the seam loads unchanged), "corridor" a corridor config.
// Throws tpgx::ConfigError naming origin and field.
EnvConfig env_config_from_json(const nlohmann::json& json, const std::string& origin);
// load_json_file + env_config_from_json. Throws tpgx::ConfigError (missing file included).
EnvConfig load_env_config(const std::filesystem::path& path);
// The config's own JSON: a forest's exactly as forest_config_to_json writes it (no "kind", so
// traces and documents of the forest stay byte-identical), a corridor's with "kind".
nlohmann::json env_config_to_json(const EnvConfig& config);

}  // namespace tpgx::env
