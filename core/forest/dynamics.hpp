#pragma once
// UAV point-mass dynamics: a commanded velocity reached under an acceleration limit.
#include <algorithm>

#include "core/forest/config.hpp"

namespace tpgx::forest {

struct UavState {
  double x = 0, y = 0, vx = 0, vy = 0;
};

// One axis: a = (v_cmd - v) / dt clamped to +-a_max; v += a dt; v clamped to +-v_max (the
// current velocity, not the command: fix 2); p += v dt.
inline void advance_axis(double v_cmd, double& v, double& p, double dt, double a_max,
                         double v_max) {
  const double a = std::clamp((v_cmd - v) / dt, -a_max, a_max);
  v = std::clamp(v + a * dt, -v_max, v_max);
  p += v * dt;
}

inline void advance_uav(UavState& s, double cmd_vx, double cmd_vy, const ForestConfig& c) {
  advance_axis(cmd_vx, s.vx, s.x, c.sim_step, c.max_acceleration, c.max_speed);
  advance_axis(cmd_vy, s.vy, s.y, c.sim_step, c.max_acceleration, c.max_speed);
}

}  // namespace tpgx::forest
