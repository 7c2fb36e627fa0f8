#include "core/env/env_config.hpp"

#include <nlohmann/json.hpp>

#include "core/forest/actions.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::env {
namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

const char* kind_name(EnvKind kind) {
  return kind == EnvKind::kForest ? "forest" : corridor::kCorridorKind;
}

const forest::ForestConfig& EnvConfig::require_forest(const std::string& what) const {
  if (const forest::ForestConfig* f = forest()) return *f;
  throw ConfigError(what + " needs a drone-forest environment; this one is a " + kind_name(kind()) +
                    " (docs/architecture.md, the environment seam)");
}

int EnvConfig::observation_size() const {
  return visit(Overloaded{[](const forest::ForestConfig& c) { return c.observation_size(); },
                          [](const corridor::CorridorConfig& c) { return c.n_beams; }});
}

int EnvConfig::scan_size() const {
  return visit(Overloaded{[](const forest::ForestConfig& c) { return c.n_lidar_beams; },
                          [](const corridor::CorridorConfig& c) { return c.n_beams; }});
}

bool EnvConfig::previous_scan() const {
  const forest::ForestConfig* f = forest();
  return f && f->previous_scan;
}

int EnvConfig::sector_minima() const {
  const forest::ForestConfig* f = forest();
  return f ? f->lidar_sector_minima : 0;
}

std::string EnvConfig::observation_description() const {
  const std::string beams = std::to_string(scan_size());
  if (!is_forest()) return beams + " beams (n_beams)";
  if (observation_size() == scan_size()) return beams + " LiDAR beams (n_lidar_beams)";
  std::string out =
      std::to_string(observation_size()) + " inputs (" + beams + " LiDAR beams (n_lidar_beams)";
  if (previous_scan()) out += " and the previous scan's";
  if (sector_minima() > 0)
    out += " and " + std::to_string(sector_minima()) + " sector minima (lidar_sector_minima)";
  return out + ")";
}

int EnvConfig::nb_actions() const {
  return visit([](const auto& c) { return c.nb_actions; });
}

int EnvConfig::max_steps() const {
  return visit([](const auto& c) { return c.max_steps; });
}

double EnvConfig::reading_range() const {
  return visit(Overloaded{[](const forest::ForestConfig& c) { return c.lidar_range; },
                          [](const corridor::CorridorConfig& c) { return c.beam_range; }});
}

double EnvConfig::goal_progress() const {
  return visit(Overloaded{[](const forest::ForestConfig& c) { return c.goal_y(); },
                          [](const corridor::CorridorConfig& c) { return c.length; }});
}

std::string EnvConfig::action_label(int action) const {
  return visit(Overloaded{
      [action](const forest::ForestConfig& c) { return forest::action_label(c, action); },
      [action](const corridor::CorridorConfig& c) { return corridor::action_label(c, action); }});
}

EnvConfig env_config_from_json(const nlohmann::json& json, const std::string& origin) {
  if (json.is_object() && json.contains("kind")) {
    const nlohmann::json& kind = json["kind"];
    if (kind == corridor::kCorridorKind) return corridor::corridor_config_from_json(json, origin);
    if (kind != "forest")
      throw ConfigError(origin + ": field 'kind': expected \"forest\" or \"corridor\", got " +
                        kind.dump());
    nlohmann::json rest = json;
    rest.erase("kind");
    return forest::forest_config_from_json(rest, origin);
  }
  return forest::forest_config_from_json(json, origin);
}

EnvConfig load_env_config(const std::filesystem::path& path) {
  return env_config_from_json(load_json_file(path), path.string());
}

nlohmann::json env_config_to_json(const EnvConfig& config) {
  return config.visit(Overloaded{
      [](const forest::ForestConfig& c) { return forest::forest_config_to_json(c); },
      [](const corridor::CorridorConfig& c) { return corridor::corridor_config_to_json(c); }});
}

}  // namespace tpgx::env
