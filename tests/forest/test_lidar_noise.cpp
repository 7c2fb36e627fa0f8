// LiDAR noise: a pure function of (noise, forest seed, step), sigma 0 is the simulator's own
// observation bit for bit, readings stay in the range, dropout reads "nothing in range", and the
// draws have the intended distribution.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <vector>

#include "core/forest/env.hpp"
#include "core/forest/lidar_noise.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::forest {
namespace {

// The observations the noisy view gives along the episode of `seed` (fixed actions).
std::vector<double> noisy_episode(const LidarNoise& noise, std::uint64_t seed, int steps) {
  ForestConfig config;
  ForestEnv env(config);
  NoisyLidar lidar(noise, config.n_lidar_beams, config.lidar_range);
  env.reset(seed);
  lidar.reset(seed);
  std::vector<double> out;
  for (int k = 0; k < steps && !env.done(); ++k) {
    const double* o = lidar.observe(env.lidar_distances());
    out.insert(out.end(), o, o + config.n_lidar_beams);
    env.step(k % 7 == 0 ? 3 : 17);
  }
  return out;
}

TEST(LidarNoise, SameSeedSameNoiseOtherSeedOtherNoise) {
  const LidarNoise noise{0.3, 0.1, 5};
  EXPECT_EQ(noisy_episode(noise, 4, 40), noisy_episode(noise, 4, 40));
  LidarNoise other = noise;
  other.seed = 6;
  EXPECT_NE(noisy_episode(noise, 4, 40), noisy_episode(other, 4, 40));
  // Another forest seed, same noise seed: another stream (compared on the same forest's scans).
  ForestConfig config;
  ForestEnv env(config);
  env.reset(4);
  NoisyLidar a(noise, config.n_lidar_beams, config.lidar_range), b = a;
  a.reset(4);
  b.reset(5);
  const double* oa = a.observe(env.lidar_distances());
  const std::vector<double> first(oa, oa + config.n_lidar_beams);
  const double* ob = b.observe(env.lidar_distances());
  EXPECT_NE(first, std::vector<double>(ob, ob + config.n_lidar_beams));
}

TEST(LidarNoise, SigmaZeroIsTheSimulatorsObservation) {
  ForestConfig config;
  ForestEnv env(config);
  NoisyLidar lidar({0, 0, 0}, config.n_lidar_beams, config.lidar_range);
  env.reset(2);
  lidar.reset(2);
  for (int k = 0; k < 50 && !env.done(); ++k) {
    const double* o = lidar.observe(env.lidar_distances());
    for (int i = 0; i < config.n_lidar_beams; ++i)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(o[i]),
                std::bit_cast<std::uint64_t>(env.observation()[i]))
          << "step " << k << " beam " << i;
    env.step(17);
  }
}

TEST(LidarNoise, ReadingsStayInTheRangeAndFollowTheDistribution) {
  ForestConfig config;
  ForestEnv env(config);
  env.reset(1);
  const double* d = env.lidar_distances();
  const double sigma = 0.2;
  NoisyLidar lidar({sigma, 0, 1}, config.n_lidar_beams, config.lidar_range);
  lidar.reset(1);
  double sum = 0, sum2 = 0;
  long n = 0, dropped = 0;
  for (int k = 0; k < 4000; ++k) {
    const double* o = lidar.observe(d);
    for (int i = 0; i < config.n_lidar_beams; ++i) {
      ASSERT_GE(o[i], 0.0);
      ASSERT_LE(o[i], 1.0);
      // Beams far from both ends of the range are not clipped: their noise is the draw itself.
      if (d[i] > 1.0 && d[i] < config.lidar_range - 1.0) {
        const double e = o[i] * config.lidar_range - d[i];
        sum += e;
        sum2 += e * e;
        ++n;
      }
    }
  }
  ASSERT_GT(n, 10000);
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sum2 / n), sigma, 0.01);
  NoisyLidar drop({0, 0.25, 1}, config.n_lidar_beams, config.lidar_range);
  drop.reset(1);
  n = 0;
  for (int k = 0; k < 2000; ++k) {
    const double* o = drop.observe(d);
    for (int i = 0; i < config.n_lidar_beams; ++i, ++n) {
      if (o[i] == 1.0 && d[i] < config.lidar_range) {
        ++dropped;
      } else if (o[i] != 1.0) {
        ASSERT_EQ(o[i], env.observation()[i]);  // sigma 0: untouched unless dropped
      }
    }
  }
  long in_range = 0;
  for (int i = 0; i < config.n_lidar_beams; ++i) in_range += d[i] < config.lidar_range;
  ASSERT_GT(in_range, 0);
  EXPECT_NEAR(static_cast<double>(dropped) / (2000.0 * in_range), 0.25, 0.02);
}

TEST(LidarNoise, RejectsBadLevels) {
  EXPECT_THROW(validate_lidar_noise({-0.1, 0, 0}), ConfigError);
  EXPECT_THROW(validate_lidar_noise({NAN, 0, 0}), ConfigError);
  EXPECT_THROW(validate_lidar_noise({INFINITY, 0, 0}), ConfigError);
  EXPECT_THROW(validate_lidar_noise({0, 1.5, 0}), ConfigError);
  EXPECT_THROW(validate_lidar_noise({0, NAN, 0}), ConfigError);
  EXPECT_NO_THROW(validate_lidar_noise({0.5, 1, 0}));
}

}  // namespace
}  // namespace tpgx::forest
