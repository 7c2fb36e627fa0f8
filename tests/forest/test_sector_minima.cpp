// ForestConfig::lidar_sector_minima: N inputs after the scan(s), input k the smallest reading of
// beams [k n / N, (k + 1) n / N) of the current scan; the scan, the episode and the readings are
// the ones without it, bit for bit; the noisy view takes the minima of its noisy scan; the field
// reads, writes only when set, and is refused when it does not divide the beams.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/forest/env.hpp"
#include "core/forest/lidar_noise.hpp"
#include "core/util/json_config.hpp"
#include "tests/forest/forest_testing.hpp"

namespace tpgx::forest {
namespace {

ForestConfig with_sectors(ForestConfig c, int sectors, bool previous_scan = false) {
  c.lidar_sector_minima = sectors;
  c.previous_scan = previous_scan;
  return c;
}

using forest_test::weave;

// The minimum of values[first, first + width), computed here apart from the code under test.
double smallest(const double* values, int first, int width) {
  double m = values[first];
  for (int i = first + 1; i < first + width; ++i) m = values[i] < m ? values[i] : m;
  return m;
}

TEST(SectorMinima, InputsAfterTheScansAreTheirSectorsMinima) {
  const ForestConfig plain = forest_test::dynamic();
  const int n = plain.n_lidar_beams;
  for (const bool previous : {false, true}) {
    const ForestConfig c = with_sectors(plain, 12, previous);
    const int at = previous ? 2 * n : n;
    ASSERT_EQ(c.observation_size(), at + 12);
    ForestEnv a(with_sectors(plain, 0, previous)), b(c);
    int sectors_below_range = 0;
    for (std::uint64_t seed : {0u, 7u, 31u}) {
      a.reset(seed);
      b.reset(seed);
      for (int k = 0; !a.done(); ++k) {
        // Everything before the sectors is the observation without them.
        ASSERT_EQ(std::vector<double>(b.observation(), b.observation() + at),
                  std::vector<double>(a.observation(), a.observation() + at))
            << "seed " << seed << " step " << k;
        for (int s = 0; s < 12; ++s) {
          ASSERT_EQ(b.observation()[at + s], smallest(b.observation(), 6 * s, 6)) << "sector " << s;
          ASSERT_EQ(b.lidar_distances()[at + s], smallest(b.lidar_distances(), 6 * s, 6));
          ASSERT_EQ(b.lidar_distances()[at + s] / c.lidar_range, b.observation()[at + s]);
          sectors_below_range += b.observation()[at + s] < 1.0;
        }
        ASSERT_EQ(a.step(weave(k)), b.step(weave(k)));
        ASSERT_EQ(a.x(), b.x());
        ASSERT_EQ(a.y(), b.y());
      }
      EXPECT_EQ(a.outcome(), b.outcome());
      EXPECT_EQ(a.tpg_score(), b.tpg_score());
    }
    EXPECT_GT(sectors_below_range, 0) << "no sector ever saw a tree: the test saw nothing";
  }
}

TEST(SectorMinima, NoisyViewTakesTheMinimaOfTheNoisyScan) {
  const ForestConfig c = with_sectors(forest_test::dynamic(), 8, true);
  const int n = c.n_lidar_beams;
  ForestEnv env(c);
  NoisyLidar with(LidarNoise{0.2, 0.05, 9}, n, c.lidar_range, true, 8),
      without(LidarNoise{0.2, 0.05, 9}, n, c.lidar_range, true);
  NoisyLidar exact(LidarNoise{0, 0, 9}, n, c.lidar_range, true, 8);
  env.reset(5);
  with.reset(5);
  without.reset(5);
  exact.reset(5);
  for (int k = 0; k < 60 && !env.done(); ++k) {
    const double* o = with.observe(env.lidar_distances());
    const double* p = without.observe(env.lidar_distances());
    ASSERT_EQ(std::vector<double>(o, o + 2 * n), std::vector<double>(p, p + 2 * n));  // same draws
    for (int s = 0; s < 8; ++s) ASSERT_EQ(o[2 * n + s], smallest(o, 9 * s, 9)) << "step " << k;
    // Without noise the view is the simulator's own observation, sectors included.
    const double* e = exact.observe(env.lidar_distances());
    ASSERT_EQ(std::vector<double>(e, e + c.observation_size()),
              std::vector<double>(env.observation(), env.observation() + c.observation_size()));
    env.step(weave(k));
  }
}

TEST(SectorMinima, ReadsWritesAndRefuses) {
  nlohmann::json j = forest_config_to_json(forest_test::dynamic());
  EXPECT_FALSE(j.contains("lidar_sector_minima"));  // configs made before the field read the same
  j["lidar_sector_minima"] = 12;
  const ForestConfig c = forest_config_from_json(j, "f.json");
  EXPECT_EQ(c.lidar_sector_minima, 12);
  EXPECT_EQ(forest_config_to_json(c), j);
  EXPECT_EQ(c.observation_size(), 84);
  for (const nlohmann::json& bad : {nlohmann::json(7), nlohmann::json(-1), nlohmann::json("12")}) {
    j["lidar_sector_minima"] = bad;
    try {
      forest_config_from_json(j, "f.json");
      FAIL() << bad << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("f.json: field 'lidar_sector_minima'"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace tpgx::forest
