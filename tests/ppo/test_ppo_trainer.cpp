// The training loop: determinism, thread-count independence, exact resume, episode seeds.
#include <gtest/gtest.h>

#include "core/ppo/trainer.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "tests/ppo/ppo_testing.hpp"

namespace tpgx::ppo {
namespace {

std::string model_after(int updates, int threads, std::uint64_t seed = 9) {
  PpoTrainer t({testing::tiny_config(), testing::static50(), seed, threads});
  for (int u = 0; u < updates; ++u) t.run_update();
  return model_to_json(t.model()).dump();
}

TEST(PpoTrainer, SameSeedSameModelBytes) {
  const std::string a = model_after(2, 2), b = model_after(2, 2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, model_after(2, 2, 10));
}

TEST(PpoTrainer, ThreadCountDoesNotChangeTheRun) {
  EXPECT_EQ(model_after(2, 1), model_after(2, 2));
}

TEST(PpoTrainer, ResumeFromCheckpointEqualsAnUninterruptedRun) {
  const auto dir = testing::scratch_dir();
  const std::string straight = model_after(3, 2);
  {
    PpoTrainer t({testing::tiny_config(), testing::static50(), 9, 2});
    t.run_update();
    t.run_update();
    t.save_checkpoint(dir / "checkpoint.cbor");
  }
  PpoTrainer resumed({testing::tiny_config(), testing::static50(), 9, 1});
  resumed.load_checkpoint(dir / "checkpoint.cbor");
  EXPECT_EQ(resumed.updates(), 2);
  EXPECT_EQ(resumed.steps(), 2u * 512);
  resumed.run_update();
  EXPECT_EQ(model_to_json(resumed.model()).dump(), straight);
}

TEST(PpoTrainer, CheckpointOfAnotherRunIsRefused) {
  const auto dir = testing::scratch_dir();
  PpoTrainer t({testing::tiny_config(), testing::static50(), 9, 1});
  t.run_update();
  t.save_checkpoint(dir / "c.cbor");
  PpoTrainer other_seed({testing::tiny_config(), testing::static50(), 8, 1});
  EXPECT_THROW(other_seed.load_checkpoint(dir / "c.cbor"), ConfigError);
  PpoConfig c = testing::tiny_config();
  c.gamma = 0.9;
  PpoTrainer other_config({c, testing::static50(), 9, 1});
  EXPECT_THROW(other_config.load_checkpoint(dir / "c.cbor"), ConfigError);
  write_file_atomic(dir / "junk.cbor", "not cbor");
  EXPECT_THROW(t.load_checkpoint(dir / "junk.cbor"), ConfigError);
}

TEST(PpoTrainer, ReportCountsStepsAndEpisodes) {
  PpoConfig c = testing::tiny_config();
  c.n_steps =
      1300;  // a fresh policy rarely collides: most first episodes run to the 1200-step limit
  PpoTrainer t({c, testing::static50(), 4, 2});
  const UpdateReport r = t.run_update();
  EXPECT_EQ(r.update, 1);
  EXPECT_EQ(r.steps, 5200u);
  EXPECT_GT(r.episodes, 0);
  EXPECT_EQ(r.recent_episodes, std::min<long>(r.episodes, 100));
  EXPECT_GE(r.clip_fraction, 0.0);
  EXPECT_GT(r.entropy, 3.0);  // near log(40) = 3.69 for a fresh policy
}

TEST(PpoTrainer, EpisodeSeedsAvoidTheEvaluationRange) {
  for (int e = 0; e < 16; ++e)
    for (std::uint64_t k = 0; k < 100; ++k) EXPECT_GE(training_episode_seed(1, e, k), 1ULL << 63);
  EXPECT_NE(training_episode_seed(1, 0, 1), training_episode_seed(1, 1, 0));
}

}  // namespace
}  // namespace tpgx::ppo
