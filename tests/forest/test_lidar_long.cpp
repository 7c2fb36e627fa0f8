// The LiDAR equivalence over many more forests and positions than the quick test (label long).
#include <gtest/gtest.h>

#include "tests/forest/lidar_check.hpp"

namespace tpgx::forest {
namespace {

TEST(LidarLong, MatchesBruteForceOnTheStudysForests) {
  forest_test::expect_lidar_matches_on_study_configs(100000, 4000, 50);
}

TEST(LidarLong, MatchesBruteForceOnUnusualLidars) {
  forest_test::expect_lidar_matches_on_unusual_configs(200000, 500, 50);
}

}  // namespace
}  // namespace tpgx::forest
