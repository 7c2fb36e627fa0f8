#include "explain/ppo_trace.hpp"

#include "core/env/episode.hpp"
#include "core/util/json_config.hpp"
#include "core/util/sha256.hpp"
#include "explain/ppo_attribution.hpp"

namespace tpgx::explain {

std::string ppo_model_hash(const ppo::PpoModel& model) {
  return sha256_hex(ppo::model_to_json(model).dump());
}

EpisodeTrace trace_ppo_episode(const ppo::PpoModel& model, const env::EnvConfig& config,
                               std::uint64_t seed) {
  if (model.policy.inputs() != config.observation_size())
    throw ConfigError("the PPO model reads " + std::to_string(model.policy.inputs()) +
                      " inputs but the environment has " + config.observation_description());
  if (model.policy.outputs() != config.nb_actions())
    throw ConfigError("the PPO model has " + std::to_string(model.policy.outputs()) +
                      " actions but the environment has " + std::to_string(config.nb_actions()) +
                      " (nb_actions)");
  EpisodeTrace t;
  t.policy = TracePolicy::kPpo;
  t.agent_hash = ppo_model_hash(model);
  t.config = config;
  t.seed = seed;
  t.observation_size = static_cast<std::uint32_t>(config.observation_size());
  t.action_count = static_cast<std::uint32_t>(config.nb_actions());
  const std::size_t max_steps = static_cast<std::size_t>(std::max(config.max_steps(), 1));
  t.steps.reserve(max_steps);
  const std::uint32_t n = t.observation_size;
  PpoPolicyProbe policy(model);
  const std::unique_ptr<env::Episode> episode = env::make_episode(config);
  env::Episode& env = *episode;
  env.reset(seed);
  double ppo_return = 0;
  while (!env.done()) {
    t.observations.insert(t.observations.end(), env.observation(), env.observation() + n);
    t.distances.insert(t.distances.end(), env.readings(), env.readings() + n);
    TraceStep& s = t.steps.emplace_back();
    s.step = static_cast<std::uint32_t>(env.steps());
    record_uav_state(s, env);
    s.first_visit = static_cast<std::uint32_t>(t.visits.size());
    s.first_run = static_cast<std::uint32_t>(t.runs.size());
    const int action = policy.greedy_action(env.observation());
    t.logits.insert(t.logits.end(), policy.last_logits().begin(), policy.last_logits().end());
    env.step(action);
    s.action_id = action;
    s.action_vertex = static_cast<std::uint32_t>(action);
    s.action_label = config.action_label(action);
    ppo_return += env.last_ppo_reward();
    s.tpg_score = env.tpg_score();
    s.ppo_reward = env.last_ppo_reward();
    s.ppo_return = ppo_return;
    s.outcome = env.outcome();
  }
  record_episode_end(t, env, ppo_return);
  return t;
}

}  // namespace tpgx::explain
