#include "python/src/forest_batch.hpp"

#include <cstring>
#include <stdexcept>

namespace tpgx::python {

RewardKind reward_kind_from_name(const std::string& name) {
  if (name == "ppo") return RewardKind::Ppo;
  if (name == "tpg") return RewardKind::Tpg;
  throw std::invalid_argument("reward: must be \"ppo\" or \"tpg\", found \"" + name + "\"");
}

ForestBatch::ForestBatch(const forest::ForestConfig& config,
                         const std::vector<std::uint64_t>& seeds, RewardKind reward, bool autoreset)
    : config_(config), reward_(reward), autoreset_enabled_(autoreset), autoreset_(seeds.size(), 0) {
  envs_.reserve(seeds.size());
  seeds_.reserve(seeds.size());
  for (std::uint64_t s : seeds) {
    envs_.emplace_back(config);
    seeds_.emplace_back(s);
  }
}

void ForestBatch::write(std::size_t i, const BatchOutput& out, double reward,
                        std::int64_t action) const {
  const forest::ForestEnv& e = envs_[i];
  const std::size_t width = static_cast<std::size_t>(config_.observation_size());
  std::memcpy(out.observations + i * width, e.observation(), width * sizeof(double));
  out.rewards[i] = reward;
  out.terminated[i] =
      e.outcome() == forest::Outcome::Collision || e.outcome() == forest::Outcome::Goal;
  out.truncated[i] = e.outcome() == forest::Outcome::Truncated;
  out.x[i] = e.x();
  out.y[i] = e.y();
  out.vx[i] = e.vx();
  out.vy[i] = e.vy();
  out.time[i] = e.time();
  out.tpg_score[i] = e.tpg_score();
  out.steps[i] = e.steps();
  out.seeds[i] = e.seed();
  out.outcomes[i] = static_cast<std::int8_t>(e.outcome());
  out.actions[i] = action;
}

void ForestBatch::reset(const std::vector<std::optional<std::uint64_t>>& seeds,
                        const BatchOutput& out) {
  if (seeds.size() != envs_.size())
    throw std::invalid_argument("reset: " + std::to_string(seeds.size()) + " seeds for " +
                                std::to_string(envs_.size()) + " environments");
  for (std::size_t i = 0; i < envs_.size(); ++i) {
    envs_[i].reset(seeds_[i].next(seeds[i]));
    autoreset_[i] = 0;
    write(i, out, 0.0, -1);
  }
  started_ = true;
}

void ForestBatch::check_actions(const std::int64_t* actions) const {
  if (!started_) throw std::logic_error("step: call reset() before the first step");
  for (std::size_t i = 0; i < envs_.size(); ++i) {
    if (!autoreset_enabled_ && envs_[i].done())
      throw std::logic_error(std::string("step: the episode has ended (") +
                             forest::outcome_name(envs_[i].outcome()) + "); call reset()");
    if (actions[i] < 0 || actions[i] >= config_.nb_actions)
      throw std::invalid_argument("actions[" + std::to_string(i) +
                                  "]: " + std::to_string(actions[i]) + " is outside [0, " +
                                  std::to_string(config_.nb_actions) + ")");
  }
}

void ForestBatch::step(const std::int64_t* actions, const BatchOutput& out, std::size_t begin,
                       std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    forest::ForestEnv& e = envs_[i];
    if (autoreset_[i]) {
      e.reset(seeds_[i].next(std::nullopt));
      autoreset_[i] = 0;
      write(i, out, 0.0, -1);
      continue;
    }
    e.step(static_cast<int>(actions[i]));
    autoreset_[i] = autoreset_enabled_ && e.done();
    write(i, out, step_reward(e, reward_), actions[i]);
  }
}

}  // namespace tpgx::python
