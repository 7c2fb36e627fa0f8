#pragma once
// Shared by the forest tests: the study's three configurations and the brute-force LiDAR.
#include <filesystem>
#include <limits>
#include <span>
#include <vector>

#include "core/forest/config.hpp"
#include "core/forest/forest.hpp"
#include "core/forest/geometry.hpp"
#include "core/forest/lidar.hpp"

namespace tpgx::forest::forest_test {

inline std::filesystem::path example_env(const char* name) {
  return std::filesystem::path(TPGX_SOURCE_DIR) / "examples" / "envs" / name;
}

inline ForestConfig static50() { return ForestConfig{}; }
// Actions that weave (fwd, then left and right), so scans change from step to step.
inline int weave(int k) { return k % 9 < 5 ? 9 : (k % 2 ? 19 : 35); }
inline ForestConfig static100() {
  ForestConfig c;
  c.n_trees = 100;
  return c;
}
inline ForestConfig dynamic() {
  ForestConfig c;
  c.y_static_limit = 10;
  return c;
}

// The reference the culled LiDAR must equal: every beam against every tree, nearest hit.
inline std::vector<double> brute_force_scan(const Lidar& lidar, std::span<const Tree> trees,
                                            double x, double y) {
  std::vector<double> out(lidar.beams(), lidar.range());
  for (int i = 0; i < lidar.beams(); ++i) {
    for (const Tree& t : trees) {
      const double hit =
          ray_circle_distance(x, y, lidar.dir_x(i), lidar.dir_y(i), t.x, t.y, t.r, lidar.range());
      out[i] = std::min(out[i], hit);
    }
  }
  return out;
}

}  // namespace tpgx::forest::forest_test
