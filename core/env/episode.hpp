#pragma once
// The environment seam's data side: one running episode of any task behind one small interface
// (reset from a seed, observation, step, outcome and scores, the state a trace records). One
// episode per thread, as ForestEnv; the concrete episodes are `final`, so generic code written as
// a template over the episode type (explain's play_episode, train::evaluate) runs the forest
// with direct calls, and code that holds an `Episode&` pays one virtual call per query.
#include <cstdint>
#include <memory>
#include <utility>

#include "core/corridor/env.hpp"
#include "core/env/env_config.hpp"
#include "core/forest/env.hpp"
#include "core/util/episode_outcome.hpp"

namespace tpgx::env {

// What a trace records of the state before each decision and at the end: time (s), position
// (m; y is the progress towards the goal) and velocity (m/s).
struct EpisodeState {
  double time = 0, x = 0, y = 0, vx = 0, vy = 0;
};

class Episode {
 public:
  virtual ~Episode() = default;
  virtual const EnvConfig& config() const = 0;
  // Starts the episode of `seed`: a pure function of (config, seed, actions).
  virtual void reset(std::uint64_t seed) = 0;
  // Applies an action. Throws std::logic_error when done, std::out_of_range for a bad action.
  virtual Outcome step(int action) = 0;
  virtual const double* observation() const = 0;  // config().observation_size() values, [0, 1]
  // The observation in metres (observation * range; the current scan is the first
  // config().scan_size() values).
  virtual const double* readings() const = 0;
  virtual Outcome outcome() const = 0;
  bool done() const { return outcome() != Outcome::Running; }
  virtual int steps() const = 0;
  virtual std::uint64_t seed() const = 0;
  virtual EpisodeState state() const = 0;
  // The study's "distance": the progress y reached (metres).
  virtual double progress() const = 0;
  virtual double tpg_score() const = 0;        // the TPG training score so far
  virtual double last_ppo_reward() const = 0;  // the PPO reward of the last step
};

// What a simulator calls its readings in metres.
inline const double* readings_of(const forest::ForestEnv& env) { return env.lidar_distances(); }
inline const double* readings_of(const corridor::CorridorEnv& env) { return env.distances(); }

// A simulator (forest::ForestEnv, corridor::CorridorEnv) behind the seam; env() is the simulator
// itself, for one environment's own features (the forest's trees, the corridor's pillars).
template <class Simulator>
class SimulatorEpisode final : public Episode {
 public:
  template <class Config>
  explicit SimulatorEpisode(const Config& config) : config_(config), env_(config) {}
  const EnvConfig& config() const override { return config_; }
  void reset(std::uint64_t seed) override { env_.reset(seed); }
  Outcome step(int action) override { return env_.step(action); }
  const double* observation() const override { return env_.observation(); }
  const double* readings() const override { return readings_of(env_); }
  Outcome outcome() const override { return env_.outcome(); }
  int steps() const override { return env_.steps(); }
  std::uint64_t seed() const override { return env_.seed(); }
  EpisodeState state() const override {
    return {env_.time(), env_.x(), env_.y(), env_.vx(), env_.vy()};
  }
  double progress() const override { return env_.y(); }
  double tpg_score() const override { return env_.tpg_score(); }
  double last_ppo_reward() const override { return env_.last_ppo_reward(); }
  const Simulator& env() const { return env_; }

 private:
  EnvConfig config_;
  Simulator env_;
};

using ForestEpisode = SimulatorEpisode<forest::ForestEnv>;
using CorridorEpisode = SimulatorEpisode<corridor::CorridorEnv>;

// A new episode of the config's kind (valid from construction: the episode of seed 0).
std::unique_ptr<Episode> make_episode(const EnvConfig& config);

// Makes the config's concrete episode and calls f(ForestEpisode&) or f(CorridorEpisode&), so that
// a template body runs with direct calls into the simulator.
template <class F>
decltype(auto) with_episode(const EnvConfig& config, F&& f) {
  if (const forest::ForestConfig* c = config.forest()) {
    ForestEpisode episode(*c);
    return std::forward<F>(f)(episode);
  }
  CorridorEpisode episode(*config.corridor());
  return std::forward<F>(f)(episode);
}

}  // namespace tpgx::env
