#pragma once
// The corridor's mutable episode state (the "data" side; CorridorConfig is the model). An episode
// is a pure function of (config, seed, actions); stepping allocates nothing.
#include <cstdint>
#include <vector>

#include "core/corridor/config.hpp"
#include "core/util/episode_outcome.hpp"

namespace tpgx::corridor {

struct Pillar {
  double x = 0, y = 0;
};

// Terminal rewards, as the forest's: the TPG score and the PPO reward share them.
inline constexpr double kGoalReward = 100;
inline constexpr double kCollisionPenalty = 5;  // metres of progress a collision costs
inline constexpr double kCollisionReward = -25;

class CorridorEnv {
 public:
  explicit CorridorEnv(const CorridorConfig& config);

  // The pillars of `seed`; the agent at (0, 0), step 0, beams measured.
  void reset(std::uint64_t seed);
  // Moves step_length along the action's heading, then collision (beats goal), goal,
  // truncation. Throws std::logic_error when done, std::out_of_range for a bad action.
  Outcome step(int action);

  const double* observation() const { return observation_.data(); }  // distance / range
  const double* distances() const { return distances_.data(); }      // metres
  double x() const { return x_; }
  double y() const { return y_; }
  double vx() const { return vx_; }
  double vy() const { return vy_; }
  double time() const { return steps_ * config_.sim_step; }
  int steps() const { return steps_; }
  Outcome outcome() const { return outcome_; }
  bool done() const { return outcome_ != Outcome::Running; }
  const std::vector<Pillar>& pillars() const { return pillars_; }
  const CorridorConfig& config() const { return config_; }
  std::uint64_t seed() const { return seed_; }

  // +100 at the goal, else y - length (5 less after a collision): progress counts.
  double tpg_score() const;
  // The PPO reward of the last step: -25 collision, +100 goal, else the y gained.
  double last_ppo_reward() const { return last_ppo_reward_; }

 private:
  void measure();

  CorridorConfig config_;
  std::vector<double> beam_dx_, beam_dy_;  // unit beam directions
  std::vector<double> step_dx_, step_dy_;  // displacement of every action
  std::vector<Pillar> pillars_;
  std::vector<double> distances_, observation_;
  double x_ = 0, y_ = 0, vx_ = 0, vy_ = 0;
  std::uint64_t seed_ = 0;
  int steps_ = 0;
  Outcome outcome_ = Outcome::Running;
  double last_ppo_reward_ = 0;
};

}  // namespace tpgx::corridor
