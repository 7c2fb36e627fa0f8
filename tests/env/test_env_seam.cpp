// The environment seam: the corridor's config and episodes, config kinds, and the forest seen
// through env::Episode deciding exactly as forest::ForestEnv.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/env/env_config.hpp"
#include "core/env/episode.hpp"
#include "core/train/forest_task.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::env {
namespace {

namespace fs = std::filesystem;
fs::path example(const char* name) {
  return fs::path(TPGX_SOURCE_DIR) / "examples" / "envs" / name;
}

TEST(EnvConfig, ForestConfigsWithoutKindStayForestConfigs) {
  for (const char* name : {"static50.json", "static100.json", "dynamic.json"}) {
    const EnvConfig c = load_env_config(example(name));
    ASSERT_TRUE(c.is_forest()) << name;
    EXPECT_EQ(*c.forest(), forest::load_forest_config(example(name))) << name;
    // No "kind" is written for a forest: its documents stay byte-identical.
    EXPECT_EQ(env_config_to_json(c), forest::forest_config_to_json(*c.forest()));
  }
  nlohmann::json j = forest::forest_config_to_json(forest::ForestConfig{});
  j["kind"] = "forest";
  EXPECT_TRUE(env_config_from_json(j, "x.json").is_forest());
}

TEST(EnvConfig, CorridorExampleLoadsAndRoundTrips) {
  const EnvConfig c = load_env_config(example("corridor.json"));
  ASSERT_EQ(c.kind(), EnvKind::kCorridor);
  EXPECT_EQ(*c.corridor(), corridor::CorridorConfig{});  // the example spells the defaults
  EXPECT_EQ(env_config_from_json(env_config_to_json(c), "round trip"), c);
  EXPECT_EQ(c.observation_size(), 7);
  EXPECT_EQ(c.nb_actions(), 5);
  EXPECT_EQ(c.action_label(2), "fwd");
  EXPECT_EQ(c.action_label(0), "right 90 deg");
  EXPECT_EQ(c.action_label(3), "left 45 deg");
  EXPECT_THROW(c.require_forest("whatif"), ConfigError);
}

TEST(EnvConfig, BadKindsAndFieldsNameTheField) {
  auto error = [](const nlohmann::json& j) {
    try {
      (void)env_config_from_json(j, "e.json");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error({{"kind", "maze"}}).find("field 'kind'"), std::string::npos);
  EXPECT_NE(error({{"kind", "corridor"}, {"n_beams", 0}}).find("field 'n_beams'"),
            std::string::npos);
  EXPECT_NE(error({{"kind", "corridor"}, {"wdith", 3}}).find("wdith"), std::string::npos);
  EXPECT_NE(error({{"kind", "corridor"}, {"agent_radius", 2}}).find("agent_radius"),
            std::string::npos);
  EXPECT_NE(error({{"kind", "corridor"}, {"version", 2}}).find("field 'version'"),
            std::string::npos);
}

TEST(CorridorEpisode, IsAPureFunctionOfSeedAndActions) {
  const corridor::CorridorConfig config;
  CorridorEpisode a(config), b(config);
  for (std::uint64_t seed : {0u, 1u, 7u}) {
    a.reset(seed);
    b.reset(seed);
    int k = 0;
    while (!a.done()) {
      const int action = (k++ % 3) + 1;  // fwd-right, fwd, fwd-left
      EXPECT_EQ(a.step(action), b.step(action));
      for (int i = 0; i < config.n_beams; ++i) ASSERT_EQ(a.observation()[i], b.observation()[i]);
    }
    EXPECT_EQ(a.state().x, b.state().x);
    EXPECT_EQ(a.tpg_score(), b.tpg_score());
  }
  a.reset(1);
  b.reset(2);
  EXPECT_NE(a.env().pillars()[0].x, b.env().pillars()[0].x);  // another seed, other pillars
}

TEST(CorridorEpisode, BeamsSeeWallsAndPillarsAndStepsEnd) {
  corridor::CorridorConfig config;
  config.n_pillars = 0;
  CorridorEpisode e(config);
  e.reset(0);
  // Beam 0 points right, beam 6 left, beam 3 forward: walls at 1.5 m, nothing ahead.
  EXPECT_DOUBLE_EQ(e.readings()[0], 1.5);
  EXPECT_DOUBLE_EQ(e.readings()[6], 1.5);
  EXPECT_DOUBLE_EQ(e.readings()[3], config.beam_range);
  EXPECT_DOUBLE_EQ(e.observation()[0], 1.5 / config.beam_range);
  int steps = 0;
  while (e.step(2) == Outcome::Running) ++steps;  // straight ahead: 24 steps of 0.5 m
  EXPECT_EQ(e.outcome(), Outcome::Goal);
  EXPECT_EQ(steps + 1, 24);
  EXPECT_EQ(e.tpg_score(), corridor::kGoalReward);
  EXPECT_THROW(e.step(2), std::logic_error);
  e.reset(0);
  EXPECT_THROW(e.step(5), std::out_of_range);
  while (e.step(0) == Outcome::Running) {}  // right into the wall
  EXPECT_EQ(e.outcome(), Outcome::Collision);
}

// An independent reference: march along each beam in 1e-4 m steps until it is inside a wall or a
// pillar (or out of range).
TEST(CorridorEpisode, BeamsMatchAMarchingReference) {
  const corridor::CorridorConfig config;
  CorridorEpisode e(config);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    e.reset(seed);
    for (int k = 0; k < 6 && !e.done(); ++k) {
      for (int i = 0; i < config.n_beams; ++i) {
        const double a = M_PI * i / (config.n_beams - 1), dx = std::cos(a), dy = std::sin(a);
        const EpisodeState s = e.state();
        double t = 0;
        for (; t < config.beam_range; t += 1e-4) {
          const double x = s.x + t * dx, y = s.y + t * dy;
          bool inside = std::abs(x) >= config.width / 2;
          for (const corridor::Pillar& p : e.env().pillars())
            inside = inside || std::hypot(x - p.x, y - p.y) <= config.pillar_radius;
          if (inside) break;
        }
        EXPECT_NEAR(e.readings()[i], std::min(t, config.beam_range), 2e-4)
            << "seed " << seed << " step " << k << " beam " << i;
      }
      e.step(k % 2 ? 1 : 3);  // zig-zag forward
    }
  }
}

TEST(ForestEpisode, DecidesAsTheForestSimulator) {
  forest::ForestConfig config;
  ForestEpisode seam(config);
  forest::ForestEnv direct(config);
  seam.reset(4);
  direct.reset(4);
  for (int k = 0; !direct.done(); ++k) {
    const int action = (k * 7) % config.nb_actions;
    EXPECT_EQ(seam.step(action), direct.step(action));
    EXPECT_EQ(seam.state().x, direct.x());
    EXPECT_EQ(seam.progress(), direct.y());
    EXPECT_EQ(seam.readings()[5], direct.lidar_distances()[5]);
    EXPECT_EQ(seam.last_ppo_reward(), direct.last_ppo_reward());
  }
  EXPECT_EQ(seam.tpg_score(), direct.tpg_score());
  EXPECT_TRUE(make_episode(EnvConfig(config))->config().is_forest());
  EXPECT_FALSE(make_episode(EnvConfig(corridor::CorridorConfig{}))->config().is_forest());
}

TEST(Evaluate, RunsTheCorridorThroughTheSeam) {
  const EnvConfig config = corridor::CorridorConfig{};
  const train::PolicyFactory forward = [] {
    return train::Policy([](const double*) { return 2; });
  };
  const train::EvalSummary one = train::evaluate(config, 0, 49, forward, 1);
  const train::EvalSummary two = train::evaluate(config, 0, 49, forward, 2);
  EXPECT_EQ(one.goals, two.goals);
  EXPECT_EQ(one.mean_final_y, two.mean_final_y);
  // Straight ahead passes every pillar on some seeds and hits one on others.
  EXPECT_GT(one.goals, 0);
  EXPECT_GT(one.collisions, 0);
  EXPECT_EQ(one.goals + one.collisions + one.truncations, 50);
}

// What the seam tells of a forest whose agents read the previous scan too.
TEST(EnvSeam, PreviousScanDoublesTheObservationNotTheScan) {
  forest::ForestConfig f;
  EXPECT_EQ(EnvConfig(f).observation_description(), "72 LiDAR beams (n_lidar_beams)");
  f.previous_scan = true;
  const EnvConfig c(f);
  EXPECT_TRUE(c.previous_scan());
  EXPECT_EQ(c.observation_size(), 144);
  EXPECT_EQ(c.scan_size(), 72);
  EXPECT_EQ(c.observation_description(),
            "144 inputs (72 LiDAR beams (n_lidar_beams) and the previous scan's)");
  EXPECT_FALSE(EnvConfig(corridor::CorridorConfig{}).previous_scan());
}

// Sector minima add inputs after the scans, not readings to the scan.
TEST(EnvSeam, SectorMinimaAddInputsNotBeams) {
  forest::ForestConfig f;
  f.lidar_sector_minima = 12;
  EXPECT_EQ(EnvConfig(f).sector_minima(), 12);
  EXPECT_EQ(EnvConfig(f).observation_size(), 84);
  EXPECT_EQ(EnvConfig(f).scan_size(), 72);
  EXPECT_EQ(
      EnvConfig(f).observation_description(),
      "84 inputs (72 LiDAR beams (n_lidar_beams) and 12 sector minima (lidar_sector_minima))");
  f.previous_scan = true;
  EXPECT_EQ(EnvConfig(f).observation_size(), 156);
  EXPECT_EQ(EnvConfig(f).observation_description(),
            "156 inputs (72 LiDAR beams (n_lidar_beams) and the previous scan's and 12 sector "
            "minima (lidar_sector_minima))");
  EXPECT_EQ(EnvConfig(corridor::CorridorConfig{}).sector_minima(), 0);
}

}  // namespace
}  // namespace tpgx::env
