#pragma once
// n drone-forest environments stepped as one batch (the vector environment's C++ side, free of
// Python): each sub-environment owns its ForestEnv and its seed stream, results are written into
// flat caller-owned arrays (numpy buffers), and a sub-environment whose episode ended is reset at
// its next step, as Gymnasium 1.x's default next-step autoreset: that step ignores its action and
// reports the new episode's first observation with reward 0, not terminated, not truncated.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/forest/config.hpp"
#include "core/forest/env.hpp"
#include "python/src/episode_seeds.hpp"

namespace tpgx::python {

// The reward a step reports: "ppo" (the study's per-step PPO reward) or "tpg" (0 on every step
// but the last, which gets the episode's TPG score, so the return is the study's TPG score).
enum class RewardKind { Ppo, Tpg };
// Throws std::invalid_argument for a name other than "ppo" and "tpg".
RewardKind reward_kind_from_name(const std::string& name);

// The reward of the step `env` has just taken.
inline double step_reward(const forest::ForestEnv& env, RewardKind kind) {
  if (kind == RewardKind::Ppo) return env.last_ppo_reward();
  return env.done() ? env.tpg_score() : 0.0;
}

// Where a batch writes, one row (or value) per sub-environment. Every pointer is required.
struct BatchOutput {
  double* observations = nullptr;  // n x observation_size
  double* rewards = nullptr;
  bool* terminated = nullptr;  // collision or goal
  bool* truncated = nullptr;   // max_steps reached
  double *x = nullptr, *y = nullptr, *vx = nullptr, *vy = nullptr, *time = nullptr;
  double* tpg_score = nullptr;
  std::int64_t* steps = nullptr;    // steps taken in the current episode
  std::uint64_t* seeds = nullptr;   // the forest seed of the current episode
  std::int8_t* outcomes = nullptr;  // forest::Outcome
  std::int64_t* actions = nullptr;  // the action taken, -1 where the step was an autoreset
};

class ForestBatch {
 public:
  // seeds.size() sub-environments; sub-environment i's stream starts at seeds[i]. Without
  // autoreset (the single environment), stepping an ended episode is an error instead.
  ForestBatch(const forest::ForestConfig& config, const std::vector<std::uint64_t>& seeds,
              RewardKind reward, bool autoreset);

  std::size_t size() const { return envs_.size(); }
  int observation_size() const { return config_.observation_size(); }
  const forest::ForestConfig& config() const { return config_; }
  const forest::ForestEnv& env(std::size_t i) const { return envs_[i]; }

  // Resets every sub-environment: seeds[i] when given, else its stream's next forest (the first
  // reset of a stream plays its starting seed). Writes the first observations; rewards 0.
  void reset(const std::vector<std::optional<std::uint64_t>>& seeds, const BatchOutput& out);
  // Throws std::invalid_argument naming the first action outside [0, nb_actions), and
  // std::logic_error before the first reset or (without autoreset) after an episode's end.
  void check_actions(const std::int64_t* actions) const;
  // Steps sub-environments [begin, end) (actions checked); safe to run slices in parallel.
  void step(const std::int64_t* actions, const BatchOutput& out, std::size_t begin,
            std::size_t end);

 private:
  void write(std::size_t i, const BatchOutput& out, double reward, std::int64_t action) const;

  forest::ForestConfig config_;
  RewardKind reward_;
  bool autoreset_enabled_;
  std::vector<forest::ForestEnv> envs_;
  std::vector<EpisodeSeeds> seeds_;
  std::vector<std::uint8_t> autoreset_;  // the episode ended at the previous step
  bool started_ = false;
};

}  // namespace tpgx::python
