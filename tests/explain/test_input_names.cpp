// Input names of the drone forest's observation: beams, the previous scan's beams, and the sector
// minima (ForestConfig::lidar_sector_minima) named by the beams they take the minimum of.
#include <gtest/gtest.h>

#include "core/env/env_config.hpp"
#include "explain/input_names.hpp"

namespace tpgx::explain {
namespace {

TEST(InputNames, SectorMinimaSayWhichBeams) {
  forest::ForestConfig c;
  c.previous_scan = true;
  c.lidar_sector_minima = 12;
  const InputNames names = env_input_names(env::EnvConfig(c));
  ASSERT_EQ(names.directions.size(), 156u);
  EXPECT_EQ(names.label(18), "b18 (fwd)");
  EXPECT_EQ(names.label(90), "b90 (fwd, previous scan)");
  EXPECT_EQ(names.label(144), "b144 (min of b0..b5, right)");
  EXPECT_EQ(names.label(147), "b147 (min of b18..b23, fwd)");
  EXPECT_EQ(names.label(150), "b150 (min of b36..b41, left)");
  EXPECT_EQ(names.label(155), "b155 (min of b66..b71, right)");
  // Without the previous scan the sectors follow the scan at once.
  c.previous_scan = false;
  EXPECT_EQ(env_input_names(env::EnvConfig(c)).label(75), "b75 (min of b18..b23, fwd)");
  // One sector a beam: each is its beam's minimum.
  EXPECT_EQ(lidar_input_names(8, false, 8).label(10), "b10 (min of b2..b2, fwd)");
}

}  // namespace
}  // namespace tpgx::explain
