#include "core/corridor/env.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/util/rng.hpp"

namespace tpgx::corridor {
namespace {

// The distance along the unit ray (dx, dy) from (x, y) to the circle (cx, cy, r), or `limit`.
double ray_to_circle(double x, double y, double dx, double dy, double cx, double cy, double r,
                     double limit) {
  const double ox = cx - x, oy = cy - y;
  const double along = ox * dx + oy * dy;
  const double across2 = ox * ox + oy * oy - along * along;
  if (across2 > r * r) return limit;
  const double t = along - std::sqrt(r * r - across2);
  return t >= 0 && t < limit ? t : (ox * ox + oy * oy <= r * r ? 0 : limit);
}

// Every corridor's pillars come from their own stream: nothing else draws from it.
constexpr std::uint64_t kPillarStream = 0xC0221D0AULL;

}  // namespace

CorridorEnv::CorridorEnv(const CorridorConfig& config)
    : config_(config), distances_(config.n_beams), observation_(config.n_beams) {
  for (int i = 0; i < config.n_beams; ++i) {
    const double a = config.n_beams == 1 ? M_PI / 2 : M_PI * i / (config.n_beams - 1);
    beam_dx_.push_back(std::cos(a));
    beam_dy_.push_back(std::sin(a));
  }
  for (int a = 0; a < config.nb_actions; ++a) {
    const double heading = action_heading(config, a);
    step_dx_.push_back(config.step_length * std::cos(heading));
    step_dy_.push_back(config.step_length * std::sin(heading));
  }
  pillars_.reserve(static_cast<std::size_t>(config.n_pillars));
  reset(0);
}

void CorridorEnv::reset(std::uint64_t seed) {
  seed_ = seed;
  Rng rng(hash_seq({kPillarStream, seed}));
  pillars_.clear();
  const double half = config_.width / 2 - config_.pillar_radius;
  for (int k = 0; k < config_.n_pillars; ++k)
    pillars_.push_back(
        {rng.uniform(-half, half), config_.length * (k + 1) / (config_.n_pillars + 1)});
  x_ = y_ = vx_ = vy_ = 0;
  steps_ = 0;
  outcome_ = Outcome::Running;
  last_ppo_reward_ = 0;
  measure();
}

void CorridorEnv::measure() {
  const double half = config_.width / 2, range = config_.beam_range;
  for (int i = 0; i < config_.n_beams; ++i) {
    const double dx = beam_dx_[i], dy = beam_dy_[i];
    double d = range;
    if (dx > 0) d = std::min(d, (half - x_) / dx);
    if (dx < 0) d = std::min(d, (-half - x_) / dx);
    for (const Pillar& p : pillars_)
      d = ray_to_circle(x_, y_, dx, dy, p.x, p.y, config_.pillar_radius, d);
    distances_[i] = std::clamp(d, 0.0, range);
    observation_[i] = distances_[i] / range;
  }
}

Outcome CorridorEnv::step(int action) {
  if (done())
    throw std::logic_error(std::string("CorridorEnv::step after the episode ended (") +
                           outcome_name(outcome_) + ")");
  if (action < 0 || action >= config_.nb_actions)
    throw std::out_of_range("corridor action " + std::to_string(action) + " outside [0, " +
                            std::to_string(config_.nb_actions) + ")");
  const double y_before = y_;
  x_ += step_dx_[action];
  y_ += step_dy_[action];
  vx_ = step_dx_[action] / config_.sim_step;
  vy_ = step_dy_[action] / config_.sim_step;
  ++steps_;
  measure();
  bool hit = std::abs(x_) + config_.agent_radius >= config_.width / 2;
  const double reach = config_.pillar_radius + config_.agent_radius;
  for (const Pillar& p : pillars_)
    hit = hit || (p.x - x_) * (p.x - x_) + (p.y - y_) * (p.y - y_) < reach * reach;
  if (hit) {
    outcome_ = Outcome::Collision;
    last_ppo_reward_ = kCollisionReward;
  } else if (y_ >= config_.length) {
    outcome_ = Outcome::Goal;
    last_ppo_reward_ = kGoalReward;
  } else {
    if (steps_ >= config_.max_steps) outcome_ = Outcome::Truncated;
    last_ppo_reward_ = y_ - y_before;
  }
  return outcome_;
}

double CorridorEnv::tpg_score() const {
  const double progress = y_ - config_.length;
  switch (outcome_) {
    case Outcome::Collision:
      return progress - kCollisionPenalty;
    case Outcome::Goal:
      return kGoalReward;
    default:
      return progress;
  }
}

}  // namespace tpgx::corridor
