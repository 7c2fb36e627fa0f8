// The LiDAR: beam layout, simple cases, and equality with the brute-force reference.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/forest/lidar.hpp"
#include "tests/forest/lidar_check.hpp"

namespace tpgx::forest {
namespace {

TEST(Lidar, BeamLayoutFollowsTheStudy) {
  const Lidar lidar(forest_test::static50());
  ASSERT_EQ(lidar.beams(), 72);
  EXPECT_EQ(lidar.dir_x(0), 1);  // right
  EXPECT_EQ(lidar.dir_y(0), 0);
  EXPECT_EQ(lidar.dir_x(18), 0);  // forward
  EXPECT_EQ(lidar.dir_y(18), 1);
  EXPECT_EQ(lidar.dir_x(36), -1);  // left
  EXPECT_EQ(lidar.dir_y(54), -1);  // backward
  EXPECT_NEAR(lidar.dir_x(1), std::cos(5 * std::numbers::pi / 180), 1e-15);
  EXPECT_NEAR(lidar.dir_y(1), std::sin(5 * std::numbers::pi / 180), 1e-15);
  for (int i = 0; i < 72; ++i) {
    EXPECT_NEAR(std::hypot(lidar.dir_x(i), lidar.dir_y(i)), 1, 1e-15);
  }
}

TEST(Lidar, SeesATreeAheadOnlyInItsBeams) {
  const Lidar lidar(forest_test::static50());
  const std::vector<Tree> trees{{0, 2, 0.5, 0}};
  std::vector<double> out(72);
  lidar.scan(trees, 0, 0, out.data());
  EXPECT_EQ(out[18], 1.5);
  // asin(0.5 / 2) = 14.5 degrees: beams 16..20 hit, 15 and 21 do not.
  for (int i = 0; i < 72; ++i) {
    if (i >= 16 && i <= 20) {
      EXPECT_LT(out[i], 3) << i;
    } else {
      EXPECT_EQ(out[i], 3) << i;
    }
  }
}

TEST(Lidar, NearestTreeWinsAndRangeCaps) {
  const Lidar lidar(forest_test::static50());
  const std::vector<Tree> trees{{0, 1.25, 0.25, 0}, {0, 2, 0.5, 0}, {0, 3.4, 0.5, 0}};  // by y
  std::vector<double> out(72);
  lidar.scan(trees, 0, 0, out.data());
  EXPECT_EQ(out[18], 1.0);
  lidar.scan(trees, 0, -1.5, out.data());  // nearest at 2.5, as the second one
  EXPECT_EQ(out[18], 2.5);
  lidar.scan(std::vector<Tree>{{0, 4.5, 0.5, 0}}, 0, 0, out.data());  // 4 m away: out of range
  EXPECT_EQ(out[18], 3);
}

TEST(Lidar, InsideATreeEveryBeamReadsZero) {
  const Lidar lidar(forest_test::static50());
  std::vector<double> out(72);
  lidar.scan(std::vector<Tree>{{1, 1, 0.5, 0}}, 1.2, 1.1, out.data());
  for (double d : out) EXPECT_EQ(d, 0);
}

TEST(Lidar, MatchesBruteForceOnTheStudysForests) {
  forest_test::expect_lidar_matches_on_study_configs(0, 1000, 12);
}

TEST(Lidar, MatchesBruteForceOnUnusualLidars) {
  forest_test::expect_lidar_matches_on_unusual_configs(5000, 100, 12);
}

}  // namespace
}  // namespace tpgx::forest
