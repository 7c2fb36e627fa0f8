#include "core/train/forest_task.hpp"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

#include "core/forest/actions.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/util/thread_pool.hpp"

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

namespace {
// A fresh episode of the type env::with_episode chose for `config`.
template <class Episode>
Episode make_episode(const env::EnvConfig& config) {
  if constexpr (std::is_same_v<Episode, env::ForestEpisode>)
    return Episode(*config.forest());
  else
    return Episode(*config.corridor());
}
}  // namespace

EvalSummary evaluate(const env::EnvConfig& config, std::uint64_t first, std::uint64_t last,
                     const PolicyFactory& make_policy, int threads,
                     const forest::LidarNoise& noise) {
  if (last < first) throw std::invalid_argument("empty seed range");
  EvalSummary s;
  s.episodes.resize(static_cast<std::size_t>(last - first + 1));
  ThreadPool pool(std::max(1, threads));
  // The concrete episode type is chosen once (with_episode), so every step is a direct call; each
  // worker thread makes its own episode of that type.
  env::with_episode(config, [&](auto& chosen) {
    using Episode = std::remove_reference_t<decltype(chosen)>;
    pool.parallel_for(s.episodes.size(), [&](int) {
      return [&, episode = make_episode<Episode>(config), policy = make_policy(),
              noisy = forest::NoisyLidar(noise, config.scan_size(), config.reading_range(),
                                         config.previous_scan(),
                                         config.sector_minima())](std::size_t i) mutable {
        s.episodes[i] = run_episode(episode, first + i, policy, noise.active() ? &noisy : nullptr);
      };
    });
  });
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
