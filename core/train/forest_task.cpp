#include "core/train/forest_task.hpp"

#include <atomic>
#include <stdexcept>
#include <thread>

#include "core/forest/actions.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"

namespace tpgx::train {

tpg::EnvironmentFactory environment_factory(const env::EnvConfig& config) {
  if (const forest::ForestConfig* forest = config.forest())
    return forest_environment_factory(*forest);
  return [corridor = *config.corridor()] {
    return std::make_unique<EpisodeLearningEnvironment<env::CorridorEpisode>>(corridor);
  };
}

tpg::EnvironmentFactory forest_environment_factory(const forest::ForestConfig& config) {
  return [config] { return std::make_unique<ForestLearningEnvironment>(config); };
}

EvalSummary evaluate(const env::EnvConfig& config, std::uint64_t first, std::uint64_t last,
                     const PolicyFactory& make_policy, int threads,
                     const forest::LidarNoise& noise) {
  if (last < first) throw std::invalid_argument("empty seed range");
  EvalSummary s;
  s.episodes.resize(static_cast<std::size_t>(last - first + 1));
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    env::with_episode(config, [&](auto& episode) {
      const Policy policy = make_policy();
      forest::NoisyLidar noisy(noise, config.observation_size(), config.reading_range());
      forest::NoisyLidar* seen = noise.active() ? &noisy : nullptr;
      for (std::size_t i = next++; i < s.episodes.size(); i = next++)
        s.episodes[i] = run_episode(episode, first + i, policy, seen);
    });
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  double y = 0;
  for (const EpisodeResult& e : s.episodes) {
    y += e.final_y;
    s.goals += e.outcome == forest::Outcome::Goal;
    s.collisions += e.outcome == forest::Outcome::Collision;
    s.truncations += e.outcome == forest::Outcome::Truncated;
  }
  const double n = static_cast<double>(s.episodes.size());
  s.accuracy = s.goals / n;
  s.mean_final_y = y / n;
  return s;
}

PolicyFactory agent_policy(const tpg::Agent& agent, std::size_t root_index) {
  if (root_index >= agent.roots.size())
    throw std::invalid_argument("root " + std::to_string(root_index) + " does not exist (" +
                                std::to_string(agent.roots.size()) + " roots)");
  auto compiled = std::make_shared<const tpg::CompiledAgent>(tpg::compile_agent(agent));
  const tpg::VertexRef root = agent.roots[root_index];
  return [compiled, root]() -> Policy {
    auto state = std::make_shared<tpg::DecisionState>(*compiled);
    return [compiled, root, state](const double* obs) {
      return tpg::decide(*compiled, *state, root, obs).action_id;
    };
  };
}

nlohmann::json eval_summary_to_json(const EvalSummary& s) {
  nlohmann::json episodes = nlohmann::json::array();
  for (const EpisodeResult& e : s.episodes)
    episodes.push_back({{"seed", e.seed},
                        {"outcome", forest::outcome_name(e.outcome)},
                        {"final_y", e.final_y},
                        {"steps", e.steps},
                        {"tpg_score", e.tpg_score},
                        {"ppo_return", e.ppo_return}});
  return {{"accuracy", s.accuracy},
          {"mean_final_y", s.mean_final_y},
          {"goals", s.goals},
          {"collisions", s.collisions},
          {"truncations", s.truncations},
          {"episodes", std::move(episodes)}};
}

}  // namespace tpgx::train
