#pragma once
// Any environment of the seam (core/env: the drone forest, the corridor) as a TPG learning
// environment (its TPG score), and the study's evaluation metrics for any policy.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/env/env_config.hpp"
#include "core/env/episode.hpp"
#include "core/forest/config.hpp"
#include "core/forest/env.hpp"
#include "core/forest/lidar_noise.hpp"
#include "core/tpg/agent.hpp"
#include "core/tpg/evolution/learning_environment.hpp"

namespace tpgx::train {

// E is a final episode type (env::ForestEpisode, env::CorridorEpisode): the trainer's one
// virtual call per step reaches the simulator directly.
template <class E>
class EpisodeLearningEnvironment final : public tpg::LearningEnvironment {
 public:
  template <class Config>
  explicit EpisodeLearningEnvironment(const Config& config) : episode_(config) {}
  int nb_actions() const override { return episode_.config().nb_actions(); }
  int observation_size() const override { return episode_.config().observation_size(); }
  std::string action_label(int action) const override {
    return episode_.config().action_label(action);
  }
  void reset(std::uint64_t seed) override { episode_.reset(seed); }
  const double* observation() const override { return episode_.observation(); }
  bool step(int action) override { return episode_.step(action) != Outcome::Running; }
  double score() const override { return episode_.tpg_score(); }

 private:
  E episode_;
};
using ForestLearningEnvironment = EpisodeLearningEnvironment<env::ForestEpisode>;

// Each worker's learning environment of the config's kind.
tpg::EnvironmentFactory environment_factory(const env::EnvConfig& config);
tpg::EnvironmentFactory forest_environment_factory(const forest::ForestConfig& config);

struct EpisodeResult {
  std::uint64_t seed = 0;
  forest::Outcome outcome = forest::Outcome::Running;
  double final_y = 0;  // the progress reached (Episode::progress)
  int steps = 0;
  double tpg_score = 0;
  double ppo_return = 0;
};

struct EvalSummary {
  std::vector<EpisodeResult> episodes;
  double accuracy = 0;      // share of episodes that reached the goal
  double mean_final_y = 0;  // the study's "distance", metres
  int goals = 0, collisions = 0, truncations = 0;
};

// A policy maps an observation to an action; make one per thread.
using Policy = std::function<int(const double* observation)>;
using PolicyFactory = std::function<Policy()>;

// With `noise`, the policy sees the noisy observation of each scan (the episode's stream).
// `Episode` is a final episode type of core/env (direct calls) or env::Episode itself.
template <class Episode>
EpisodeResult run_episode(Episode& env, std::uint64_t seed, const Policy& policy,
                          forest::NoisyLidar* noise = nullptr) {
  env.reset(seed);
  if (noise) noise->reset(seed);
  EpisodeResult r;
  r.seed = seed;
  while (!env.done()) {
    env.step(policy(noise ? noise->observe(env.readings()) : env.observation()));
    r.ppo_return += env.last_ppo_reward();
  }
  r.outcome = env.outcome();
  r.final_y = env.progress();
  r.steps = env.steps();
  r.tpg_score = env.tpg_score();
  return r;
}
// Episodes for seeds first..last (inclusive), on `threads` threads; results in seed order. An
// active `noise` perturbs what the policy sees (forest/lidar_noise.hpp, on the readings of any
// environment), deterministically per seed.
EvalSummary evaluate(const env::EnvConfig& config, std::uint64_t first, std::uint64_t last,
                     const PolicyFactory& make_policy, int threads = 1,
                     const forest::LidarNoise& noise = {});
// A TPG agent's policy from one of its roots.
PolicyFactory agent_policy(const tpg::Agent& agent, std::size_t root_index = 0);

nlohmann::json eval_summary_to_json(const EvalSummary& summary);

}  // namespace tpgx::train
