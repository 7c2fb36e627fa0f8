#include "core/forest/config.hpp"

#include <string>

#include <nlohmann/json.hpp>

#include <cmath>

#include "core/util/json_config.hpp"

namespace tpgx::forest {
namespace {

// Generous bounds: they catch typos and nonsense (negative sizes, NaN) without forbidding
// experiments. Cross-field rules are checked after every field is read.
constexpr double kMaxCoordinate = 1e6;
constexpr double kMaxLength = 1e3;
constexpr int kMaxCount = 1'000'000;
constexpr double kMaxPlacementChecks = 1e9;

// `allow_empty`: min == max is a valid degenerate range (e.g. every tree of one radius).
void read_interval(JsonFields& parent, const char* key, Interval& out, double lo, double hi,
                   bool allow_empty = false) {
  JsonFields f = parent.object(key);
  f.read("min", out.min, lo, hi);
  f.read("max", out.max, lo, hi);
  f.reject_unknown();
  if (out.min > out.max || (!allow_empty && out.min == out.max)) {
    f.fail("max", allow_empty ? "must not be less than min" : "must be greater than min");
  }
}

}  // namespace

ForestConfig forest_config_from_json(const nlohmann::json& json, const std::string& origin) {
  ForestConfig c;
  JsonFields f(json, origin);
  f.read("version", c.version, 1, 1);
  f.read("sim_step", c.sim_step, 1e-6, 10);
  read_interval(f, "x_lim", c.x_lim, -kMaxCoordinate, kMaxCoordinate);
  read_interval(f, "y_lim", c.y_lim, -kMaxCoordinate, kMaxCoordinate);
  c.y_static_limit = c.y_lim.max;  // absent -> static forest, whatever y_lim says
  f.read("y_static_limit", c.y_static_limit, -kMaxCoordinate, kMaxCoordinate);
  f.read("n_trees", c.n_trees, 0, kMaxCount);
  read_interval(f, "tree_radius_lim", c.tree_radius_lim, 1e-3, kMaxLength, true);
  f.read("n_lidar_beams", c.n_lidar_beams, 1, 36000);
  f.read("lidar_range", c.lidar_range, 1e-3, kMaxLength);
  f.read("min_tree_spare_distance", c.min_tree_spare_distance, 0, kMaxLength);
  f.read("max_spawn_attempts", c.max_spawn_attempts, 1, kMaxCount);
  f.read("max_speed", c.max_speed, 1e-6, kMaxLength);
  f.read("max_acceleration", c.max_acceleration, 1e-6, 1e6);
  f.read("drone_width", c.drone_width, 1e-6, kMaxLength);
  f.read("drone_height", c.drone_height, 1e-6, kMaxLength);
  f.read("nb_actions", c.nb_actions, 1, 100'000);
  f.read("nb_directions", c.nb_directions, 1, 360);
  f.read("max_tree_speed", c.max_tree_speed, 0, kMaxLength);
  f.read("max_steps", c.max_steps, 1, 1'000'000'000);
  std::string score = "study";
  f.read("tpg_score", score);
  if (score == "progress")
    c.tpg_score = TpgScore::kProgress;
  else if (score != "study")
    f.fail("tpg_score", "expected \"study\" or \"progress\", got \"" + score + "\"");
  f.read("previous_scan", c.previous_scan);
  f.read("lidar_sector_minima", c.lidar_sector_minima, 0, 36000);
  f.reject_unknown();

  // The UAV starts at the origin: it must start inside the area, below the goal line.
  if (!(c.x_lim.min < 0 && 0 < c.x_lim.max)) {
    f.fail("x_lim", "the start x = 0 must lie strictly inside [min, max]");
  }
  if (!(c.y_lim.min < 0)) f.fail("y_lim.min", "must be below the start y = 0");
  if (!(c.goal_y() > 0))
    f.fail("y_lim.max", "the goal line y_lim.max - 2 must be above the start y = 0");
  if (!(c.y_static_limit > c.y_lim.min && c.y_static_limit <= c.y_lim.max)) {
    f.fail("y_static_limit", "must lie in (y_lim.min, y_lim.max]");
  }
  if (c.lidar_sector_minima > 0 && c.n_lidar_beams % c.lidar_sector_minima != 0) {
    f.fail("lidar_sector_minima", "must divide n_lidar_beams (" + std::to_string(c.n_lidar_beams) +
                                      ") so that every sector holds as many beams");
  }
  if (c.nb_actions % c.nb_directions != 0) {
    f.fail("nb_actions",
           "must be a multiple of nb_directions (" + std::to_string(c.nb_directions) + ")");
  }
  // Placing a tree checks each try against every tree placed so far: bound the work per forest
  // (the study's forests need about 10^5 checks; a forest is generated for every episode).
  const double placement_checks =
      static_cast<double>(c.n_trees) * c.n_trees * static_cast<double>(c.max_spawn_attempts);
  if (placement_checks > kMaxPlacementChecks) {
    f.fail("max_spawn_attempts",
           "n_trees^2 * max_spawn_attempts = " +
               std::to_string(static_cast<long long>(placement_checks)) +
               " placement checks per forest, above the bound of 10^9 (a forest would take "
               "minutes to hours): lower either");
  }
  // One reflection per step must bring a moving tree back inside (see move_trees).
  if (c.max_tree_speed * c.sim_step > c.x_lim.max - c.x_lim.min) {
    f.fail("max_tree_speed", "max_tree_speed * sim_step exceeds the width of x_lim");
  }
  return c;
}

ForestConfig load_forest_config(const std::filesystem::path& path) {
  return forest_config_from_json(load_json_file(path), path.string());
}

nlohmann::json forest_config_to_json(const ForestConfig& c) {
  auto interval = [](const Interval& i) { return nlohmann::json{{"min", i.min}, {"max", i.max}}; };
  nlohmann::json j{
      {"version", c.version},
      {"sim_step", c.sim_step},
      {"x_lim", interval(c.x_lim)},
      {"y_lim", interval(c.y_lim)},
      {"y_static_limit", c.y_static_limit},
      {"n_trees", c.n_trees},
      {"tree_radius_lim", interval(c.tree_radius_lim)},
      {"n_lidar_beams", c.n_lidar_beams},
      {"lidar_range", c.lidar_range},
      {"min_tree_spare_distance", c.min_tree_spare_distance},
      {"max_spawn_attempts", c.max_spawn_attempts},
      {"max_speed", c.max_speed},
      {"max_acceleration", c.max_acceleration},
      {"drone_width", c.drone_width},
      {"drone_height", c.drone_height},
      {"nb_actions", c.nb_actions},
      {"nb_directions", c.nb_directions},
      {"max_tree_speed", c.max_tree_speed},
      {"max_steps", c.max_steps},
  };
  // Written only when not the study's, so configs and provenance made before it read the same.
  if (c.tpg_score == TpgScore::kProgress) j["tpg_score"] = "progress";
  if (c.previous_scan) j["previous_scan"] = true;
  if (c.lidar_sector_minima > 0) j["lidar_sector_minima"] = c.lidar_sector_minima;
  return j;
}

}  // namespace tpgx::forest
