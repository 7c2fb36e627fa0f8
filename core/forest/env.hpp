#pragma once
// The mutable episode state of the drone forest (the "data" side, as MuJoCo's mjData): any number
// of environments run against copies of one ForestConfig, each owning its forest and state, so
// two never disturb each other. An episode is a pure function of (config, seed, actions).
#include <cstdint>
#include <vector>

#include "core/forest/actions.hpp"
#include "core/forest/config.hpp"
#include "core/forest/dynamics.hpp"
#include "core/forest/forest.hpp"
#include "core/forest/lidar.hpp"
#include "core/util/episode_outcome.hpp"

namespace tpgx::forest {

// The outcome of an episode (core/util/episode_outcome.hpp), under its historical name.
using tpgx::Outcome;
using tpgx::outcome_name;

// Terminal rewards of the study (both agents).
inline constexpr double kCollisionReward = -25;
inline constexpr double kGoalReward = 100;
// TpgScore::kProgress: what a collision costs, in metres of progress.
inline constexpr double kProgressCollisionPenalty = 5;

class ForestEnv {
 public:
  // Valid from construction: the forest of seed 0 with its first scan (fix 5).
  explicit ForestEnv(const ForestConfig& config);

  // The forest of `seed`; the UAV at (0, 0) at rest, step 0, LiDAR scanned.
  void reset(std::uint64_t seed);
  // Move UAV, move trees, time += dt, LiDAR scan, then collision (beats goal), goal, truncation.
  // Allocates nothing. Throws std::logic_error when the episode is done, std::out_of_range for an
  // action outside [0, nb_actions).
  Outcome step(int action);

  // config().observation_size() values: the scan (distance / range, [0, 1]), then the
  // previous-scan block when config().previous_scan asks for one, then the sector minima of the
  // current scan when config().lidar_sector_minima asks for them.
  const double* observation() const { return observation_.data(); }
  const double* lidar_distances() const { return distances_.data(); }  // the same in metres
  double x() const { return uav_.x; }
  double y() const { return uav_.y; }
  double vx() const { return uav_.vx; }
  double vy() const { return uav_.vy; }
  double time() const { return steps_ * config_.sim_step; }  // s; a product, so it never drifts
  int steps() const { return steps_; }
  Outcome outcome() const { return outcome_; }
  bool done() const { return outcome_ != Outcome::Running; }
  // Current positions (moving trees move), sorted by y (see generate_forest).
  const std::vector<Tree>& trees() const { return trees_; }
  const ForestConfig& config() const { return config_; }
  std::uint64_t seed() const { return seed_; }

  // The TPG score of the episode so far: -25 after a collision, +100 at the goal, else y - goal_y.
  double tpg_score() const;
  // The PPO reward of the last step (0 before the first): -25 collision, +100 goal, else
  // dy = y_k - y_(k-1), doubled when negative (the paper's equation; see docs/forest.md).
  double last_ppo_reward() const { return last_ppo_reward_; }

 private:
  void scan();
  void keep_as_previous_scan();  // copies the current scan into the previous-scan block
  void write_sectors();          // the current scan's sector minima, after the scan(s)

  ForestConfig config_;
  Lidar lidar_;
  std::vector<ActionVelocity> commands_;  // action_velocity of every action, computed once
  std::vector<Tree> trees_;
  std::size_t first_moving_ = 0;  // trees_[first_moving_, end) move
  std::vector<double> distances_, observation_;
  UavState uav_;
  std::uint64_t seed_ = 0;
  int steps_ = 0;
  Outcome outcome_ = Outcome::Running;
  double last_ppo_reward_ = 0;
};

}  // namespace tpgx::forest
