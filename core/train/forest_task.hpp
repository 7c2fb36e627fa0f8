#pragma once
// The drone forest as a TPG learning environment (the study's TPG score), and the study's
// evaluation metrics for any policy.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/forest/config.hpp"
#include "core/forest/env.hpp"
#include "core/forest/lidar_noise.hpp"
#include "core/tpg/agent.hpp"
#include "core/tpg/evolution/learning_environment.hpp"

namespace tpgx::train {

class ForestLearningEnvironment final : public tpg::LearningEnvironment {
 public:
  explicit ForestLearningEnvironment(const forest::ForestConfig& config) : env_(config) {}
  int nb_actions() const override { return env_.config().nb_actions; }
  int observation_size() const override { return env_.config().n_lidar_beams; }
  std::string action_label(int action) const override;
  void reset(std::uint64_t seed) override { env_.reset(seed); }
  const double* observation() const override { return env_.observation(); }
  bool step(int action) override { return env_.step(action) != forest::Outcome::Running; }
  double score() const override { return env_.tpg_score(); }

 private:
  forest::ForestEnv env_;
};

tpg::EnvironmentFactory forest_environment_factory(const forest::ForestConfig& config);

struct EpisodeResult {
  std::uint64_t seed = 0;
  forest::Outcome outcome = forest::Outcome::Running;
  double final_y = 0;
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
EpisodeResult run_episode(forest::ForestEnv& env, std::uint64_t seed, const Policy& policy,
                          forest::NoisyLidar* noise = nullptr);
// Episodes for seeds first..last (inclusive), on `threads` threads; results in seed order. An
// active `noise` perturbs what the policy sees (forest/lidar_noise.hpp), deterministically per
// seed.
EvalSummary evaluate(const forest::ForestConfig& config, std::uint64_t first, std::uint64_t last,
                     const PolicyFactory& make_policy, int threads = 1,
                     const forest::LidarNoise& noise = {});
// A TPG agent's policy from one of its roots.
PolicyFactory agent_policy(const tpg::Agent& agent, std::size_t root_index = 0);

nlohmann::json eval_summary_to_json(const EvalSummary& summary);

}  // namespace tpgx::train
