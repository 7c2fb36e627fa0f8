#pragma once
// The PPO training loop of SB3 (OnPolicyAlgorithm.learn, PPO.train) over n_envs episodes of one
// environment of the seam (core/env: a drone forest or the corridor).
//
// Threads: the environments are split into two fixed groups, each stepped with its own batched
// forward pass; the minibatch step computes the policy network's gradient on one thread and the
// value network's on the other (they share nothing but the global gradient norm). Nothing depends
// on which thread runs what, so a run is the same at 1 or 2 threads (more are not used).
#include <cstdint>
#include <filesystem>
#include <memory>

#include "core/env/env_config.hpp"
#include "core/ppo/config.hpp"
#include "core/ppo/model.hpp"

namespace tpgx::ppo {

struct TrainerSetup {
  PpoConfig config;
  env::EnvConfig env;
  std::uint64_t seed = 0;
  int threads = 0;  // 0: min(2, hardware threads)
};

struct UpdateReport {
  long update = 0;          // updates done so far (1 after the first)
  std::uint64_t steps = 0;  // environment steps so far
  long episodes = 0;        // episodes finished so far
  // Over the last (up to) 100 finished episodes, as SB3's ep_rew_mean.
  int recent_episodes = 0;
  double mean_return = 0, mean_length = 0, goal_rate = 0, collision_rate = 0;
  // Means over this update's minibatches.
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double explained_variance = 0;  // of the rollout's values against its returns
  double rollout_seconds = 0, train_seconds = 0;
};

// Seed of environment `env_index`'s episode number `episode`: a hash with the top bit set, so it
// never falls in an evaluation range of small seeds.
std::uint64_t training_episode_seed(std::uint64_t run_seed, int env_index, std::uint64_t episode);

class PpoTrainer {
 public:
  explicit PpoTrainer(const TrainerSetup& setup);
  ~PpoTrainer();
  PpoTrainer(const PpoTrainer&) = delete;
  PpoTrainer& operator=(const PpoTrainer&) = delete;

  // One rollout of n_steps x n_envs, then n_epochs of minibatch updates.
  UpdateReport run_update();

  std::uint64_t steps() const;
  long updates() const;
  int threads() const;
  // The current networks, with steps_trained and updates filled in.
  const PpoModel& model() const;

  // Everything a run needs to continue exactly (networks, Adam moments, counters, each
  // environment's episode count and current episode's actions, the recent-episode window),
  // written atomically as CBOR. Random streams are hashes of counters, so no generator state.
  void save_checkpoint(const std::filesystem::path& path) const;
  // Throws tpgx::ConfigError when the file is unreadable or was written with another config,
  // environment or seed.
  void load_checkpoint(const std::filesystem::path& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tpgx::ppo
