#pragma once
// The LiDAR equivalence check, shared by the quick and the long test: the culled scan must equal
// the brute-force reference bit for bit, from random positions in random forests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/forest/lidar.hpp"
#include "core/util/rng.hpp"
#include "tests/forest/forest_testing.hpp"

namespace tpgx::forest::forest_test {

// Positions: uniform over the area, plus some just around a tree's surface (the cases where
// rounding would matter). Returns how many beams hit something, to show the test saw hits.
inline std::uint64_t expect_lidar_matches_brute_force(const ForestConfig& c,
                                                      std::uint64_t first_seed, int forests,
                                                      int positions) {
  const Lidar lidar(c);
  std::vector<double> out(c.n_lidar_beams);
  std::uint64_t hits = 0;
  Rng rng(first_seed ^ 0x5eedULL);
  for (int f = 0; f < forests; ++f) {
    const auto trees = generate_forest(c, first_seed + f);
    for (int p = 0; p < positions; ++p) {
      double x = rng.uniform(c.x_lim.min, c.x_lim.max), y = rng.uniform(c.y_lim.min, c.y_lim.max);
      if (p % 3 == 0 && !trees.empty()) {
        const Tree& t = trees[rng.below(trees.size())];
        const double angle = rng.uniform(0, 2 * std::numbers::pi);
        // On the surface within rounding, or a little outside it.
        const double d =
            p % 2 == 0 ? t.r * (1 + rng.uniform(-1e-12, 1e-12)) : t.r + rng.uniform(0, 0.5);
        x = t.x + d * std::cos(angle);
        y = t.y + d * std::sin(angle);
      }
      lidar.scan(trees, x, y, out.data());
      const auto expected = brute_force_scan(lidar, trees, x, y);
      for (int i = 0; i < c.n_lidar_beams; ++i) {
        if (out[i] != expected[i]) {  // report the first difference only
          ADD_FAILURE() << "forest " << first_seed + f << " at (" << x << ", " << y << ") beam "
                        << i << ": " << out[i] << " != " << expected[i];
          return hits;
        }
        hits += out[i] < c.lidar_range;
      }
    }
  }
  return hits;
}

// Unusual LiDARs and trees: few and many beams, short and long ranges, big trees.
inline std::vector<ForestConfig> unusual_lidar_configs() {
  std::vector<ForestConfig> configs;
  for (int beams : {1, 2, 3, 7, 360, 1000}) {
    ForestConfig c;
    c.n_lidar_beams = beams;
    configs.push_back(c);
  }
  ForestConfig far = static100();
  far.lidar_range = 12;
  configs.push_back(far);
  ForestConfig near = static100();
  near.lidar_range = 0.3;
  configs.push_back(near);
  ForestConfig big = dynamic();
  big.tree_radius_lim = {0.5, 3};
  big.min_tree_spare_distance = 0;
  configs.push_back(big);
  return configs;
}

// The check over the study's three configurations, and over the unusual ones.
inline void expect_lidar_matches_on_study_configs(std::uint64_t first_seed, int forests,
                                                  int positions) {
  for (const ForestConfig& c : {static50(), static100(), dynamic()}) {
    EXPECT_GT(expect_lidar_matches_brute_force(c, first_seed, forests, positions), 10000u);
  }
}
inline void expect_lidar_matches_on_unusual_configs(std::uint64_t first_seed, int forests,
                                                    int positions) {
  for (const ForestConfig& c : unusual_lidar_configs()) {
    EXPECT_GT(expect_lidar_matches_brute_force(c, first_seed, forests, positions), 0u);
  }
}

}  // namespace tpgx::forest::forest_test
