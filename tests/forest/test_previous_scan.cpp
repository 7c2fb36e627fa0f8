// ForestConfig::previous_scan: the observation is [current scan, previous scan], the first scan
// repeated at the first step; the scan itself, the episode and the readings are the ones without
// it, bit for bit; the noisy view keeps its own previous noisy scan; the field reads, writes and
// is refused with a wrong type.
#include <gtest/gtest.h>

#include <vector>

#include <nlohmann/json.hpp>

#include "core/forest/env.hpp"
#include "core/forest/lidar_noise.hpp"
#include "core/util/json_config.hpp"
#include "tests/forest/forest_testing.hpp"

namespace tpgx::forest {
namespace {

ForestConfig with_previous_scan(ForestConfig c) {
  c.previous_scan = true;
  return c;
}

using forest_test::weave;

TEST(PreviousScan, ObservationIsTheScanThenTheScanBefore) {
  const ForestConfig plain = forest_test::dynamic();
  const ForestConfig twice = with_previous_scan(plain);
  ASSERT_EQ(twice.observation_size(), 2 * plain.n_lidar_beams);
  const int n = plain.n_lidar_beams;
  ForestEnv a(plain), b(twice);
  for (std::uint64_t seed : {0u, 7u, 31u}) {
    a.reset(seed);
    b.reset(seed);
    std::vector<double> last(a.observation(), a.observation() + n);  // the first scan, repeated
    for (int k = 0; !a.done(); ++k) {
      ASSERT_EQ(std::vector<double>(b.observation(), b.observation() + n),
                std::vector<double>(a.observation(), a.observation() + n))
          << "seed " << seed << " step " << k;
      ASSERT_EQ(std::vector<double>(b.observation() + n, b.observation() + 2 * n), last);
      for (int i = 0; i < 2 * n; ++i)  // readings are the observation in metres
        ASSERT_EQ(b.lidar_distances()[i] / twice.lidar_range, b.observation()[i]);
      last.assign(a.observation(), a.observation() + n);
      ASSERT_EQ(a.step(weave(k)), b.step(weave(k)));
      ASSERT_EQ(a.x(), b.x());
      ASSERT_EQ(a.y(), b.y());
    }
    EXPECT_EQ(a.outcome(), b.outcome());
    EXPECT_EQ(a.tpg_score(), b.tpg_score());
  }
}

TEST(PreviousScan, ResetForgetsTheLastEpisode) {
  const ForestConfig c = with_previous_scan(forest_test::dynamic());
  const int n = c.n_lidar_beams;
  ForestEnv env(c);
  for (int k = 0; k < 40 && !env.done(); ++k) env.step(weave(k));
  env.reset(3);
  EXPECT_EQ(std::vector<double>(env.observation(), env.observation() + n),
            std::vector<double>(env.observation() + n, env.observation() + 2 * n));
  ForestEnv fresh(c);
  fresh.reset(3);
  EXPECT_EQ(std::vector<double>(env.observation(), env.observation() + 2 * n),
            std::vector<double>(fresh.observation(), fresh.observation() + 2 * n));
}

TEST(PreviousScan, NoisyViewKeepsItsOwnPreviousScan) {
  const ForestConfig c = with_previous_scan(forest_test::dynamic());
  const int n = c.n_lidar_beams;
  const LidarNoise noise{0.2, 0.05, 9};
  ForestEnv env(c);
  NoisyLidar twice(noise, n, c.lidar_range, true), once(noise, n, c.lidar_range);
  env.reset(5);
  twice.reset(5);
  once.reset(5);
  std::vector<double> last;
  for (int k = 0; k < 60 && !env.done(); ++k) {
    const double* o2 = twice.observe(env.lidar_distances());
    const double* o1 = once.observe(env.lidar_distances());
    const std::vector<double> current(o2, o2 + n);
    ASSERT_EQ(current, std::vector<double>(o1, o1 + n)) << "step " << k;  // the same draws
    if (last.empty()) last = current;  // the first step repeats its scan
    ASSERT_EQ(std::vector<double>(o2 + n, o2 + 2 * n), last) << "step " << k;
    last = current;
    env.step(weave(k));
  }
  // A new episode starts its block again.
  env.reset(6);
  twice.reset(6);
  const double* o = twice.observe(env.lidar_distances());
  EXPECT_EQ(std::vector<double>(o, o + n), std::vector<double>(o + n, o + 2 * n));
}

TEST(PreviousScan, ReadsWritesAndRefuses) {
  nlohmann::json j = forest_config_to_json(forest_test::dynamic());
  EXPECT_FALSE(j.contains("previous_scan"));  // configs made before the field read the same
  j["previous_scan"] = true;
  const ForestConfig c = forest_config_from_json(j, "f.json");
  EXPECT_TRUE(c.previous_scan);
  EXPECT_EQ(forest_config_to_json(c), j);
  EXPECT_EQ(c.observation_size(), 144);
  j["previous_scan"] = "raw";
  try {
    forest_config_from_json(j, "f.json");
    FAIL() << "a string was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("f.json: field 'previous_scan'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tpgx::forest
