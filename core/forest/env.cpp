#include "core/forest/env.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/forest/collision.hpp"
#include "core/forest/lidar_sectors.hpp"

namespace tpgx::forest {
namespace {

// An upper bound on the trees of any forest of `c` (capped: it only sizes a reservation), so
// that reset() allocates nothing either.
std::size_t max_forest_size(const ForestConfig& c) {
  std::size_t rows = 0;
  if (c.is_dynamic()) {
    const double row_height = 2 * c.tree_radius_lim.min + c.min_tree_spare_distance;
    rows = static_cast<std::size_t>(
        std::min(4096.0, std::floor((c.y_lim.max - c.y_lim.min) / row_height) + 1));
  }
  return static_cast<std::size_t>(c.n_trees) + rows;
}

}  // namespace

ForestEnv::ForestEnv(const ForestConfig& config)
    : config_(config),
      lidar_(config),
      distances_(config.observation_size()),
      observation_(config.observation_size()) {
  trees_.reserve(max_forest_size(config));
  commands_.reserve(config.nb_actions);
  for (int a = 0; a < config.nb_actions; ++a) commands_.push_back(action_velocity(config, a));
  reset(0);
}

void ForestEnv::reset(std::uint64_t seed) {
  seed_ = seed;
  generate_forest_into(config_, seed, trees_);
  // Static trees (vx == 0) come first; a moving tree drawn with vx == 0 would not move anyway.
  first_moving_ = 0;
  while (first_moving_ < trees_.size() && trees_[first_moving_].vx == 0) ++first_moving_;
  uav_ = UavState{};
  steps_ = 0;
  outcome_ = Outcome::Running;
  last_ppo_reward_ = 0;
  scan();
  if (config_.previous_scan) keep_as_previous_scan();  // no scan before the first: repeat it
}

void ForestEnv::write_sectors() {
  const int n = config_.n_lidar_beams, sectors = config_.lidar_sector_minima;
  const int at = config_.scans_size();
  write_sector_minima(distances_.data(), n, sectors, distances_.data() + at);
  // Each minimum is one of the readings, so dividing it gives the observation's minimum exactly.
  for (int k = at; k < at + sectors; ++k) observation_[k] = distances_[k] / config_.lidar_range;
}

void ForestEnv::keep_as_previous_scan() {
  const int n = config_.n_lidar_beams;
  std::copy_n(distances_.data(), n, distances_.data() + n);
  std::copy_n(observation_.data(), n, observation_.data() + n);
}

void ForestEnv::scan() {
  lidar_.scan(trees_, uav_.x, uav_.y, distances_.data());
  const int n = lidar_.beams();
  for (int i = 0; i < n; ++i) observation_[i] = distances_[i] / config_.lidar_range;
  if (config_.lidar_sector_minima > 0) write_sectors();
}

Outcome ForestEnv::step(int action) {
  if (done()) {
    throw std::logic_error(std::string("ForestEnv::step after the episode ended (") +
                           outcome_name(outcome_) + ")");
  }
  check_action(config_, action);
  const double y_before = uav_.y;
  advance_uav(uav_, commands_[action].vx, commands_[action].vy, config_);
  for (std::size_t i = first_moving_; i < trees_.size(); ++i) {
    advance_tree(trees_[i], config_.sim_step, config_.x_lim);
  }
  ++steps_;
  if (config_.previous_scan) keep_as_previous_scan();  // the last scan, before the new one
  scan();

  if (outside_area(config_, uav_.x, uav_.y) || body_hits_tree(config_, trees_, uav_.x, uav_.y)) {
    outcome_ = Outcome::Collision;
    last_ppo_reward_ = kCollisionReward;
  } else if (uav_.y >= config_.goal_y()) {
    outcome_ = Outcome::Goal;
    last_ppo_reward_ = kGoalReward;
  } else {
    if (steps_ >= config_.max_steps) outcome_ = Outcome::Truncated;
    const double dy = uav_.y - y_before;
    last_ppo_reward_ = dy < 0 ? 2 * dy : dy;
  }
  return outcome_;
}

double ForestEnv::tpg_score() const {
  const double progress = uav_.y - config_.goal_y();
  switch (outcome_) {
    case Outcome::Collision:
      return config_.tpg_score == TpgScore::kProgress ? progress - kProgressCollisionPenalty
                                                      : kCollisionReward;
    case Outcome::Goal:
      return kGoalReward;
    default:
      return progress;
  }
}

}  // namespace tpgx::forest
