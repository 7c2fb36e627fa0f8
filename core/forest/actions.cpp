#include "core/forest/actions.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace tpgx::forest {
namespace {

struct Decoded {
  int direction;  // 0 = forward, counter-clockwise
  int level;      // 1..levels
  int levels;
};

Decoded decode(const ForestConfig& c, int action) {
  check_action(c, action);
  const int levels = c.nb_actions / c.nb_directions;
  return {action / levels, action % levels + 1, levels};
}

// The heading in quarter turns from forward when it lies on an axis, else -1.
int axis_of(const ForestConfig& c, int direction) {
  return 4 * direction % c.nb_directions == 0 ? 4 * direction / c.nb_directions : -1;
}

}  // namespace

void check_action(const ForestConfig& c, int action) {
  if (action < 0 || action >= c.nb_actions) {
    throw std::out_of_range("action " + std::to_string(action) + " is outside [0, " +
                            std::to_string(c.nb_actions) + ")");
  }
}

ActionVelocity action_velocity(const ForestConfig& c, int action) {
  const Decoded a = decode(c, action);
  const double speed = static_cast<double>(a.level) / a.levels * c.max_speed;
  // Axis headings exactly, so a forward command has vx == 0 (no drift from cos(pi/2)).
  static constexpr double kAxisX[] = {0, -1, 0, 1}, kAxisY[] = {1, 0, -1, 0};
  const int axis = axis_of(c, a.direction);
  if (axis >= 0) return {kAxisX[axis] * speed, kAxisY[axis] * speed};
  const double heading =
      std::numbers::pi / 2 + 2 * std::numbers::pi * a.direction / c.nb_directions;
  return {std::cos(heading) * speed, std::sin(heading) * speed};
}

std::string action_label(const ForestConfig& c, int action) {
  const Decoded a = decode(c, action);
  static const char* const kAxisNames[] = {"fwd", "left", "back", "right"};
  const int axis = axis_of(c, a.direction);
  char heading[32];
  if (axis >= 0) {
    std::snprintf(heading, sizeof heading, "%s", kAxisNames[axis]);
  } else {
    std::snprintf(heading, sizeof heading, "%g deg", 360.0 * a.direction / c.nb_directions);
  }
  // One decimal when it is exact (0.6, 1.0), else up to three significant digits (0.333).
  const double speed = static_cast<double>(a.level) / a.levels * c.max_speed;
  char text[64];
  if (std::fabs(speed * 10 - std::round(speed * 10)) < 1e-9) {
    std::snprintf(text, sizeof text, "%s %.1f m/s", heading, speed);
  } else {
    std::snprintf(text, sizeof text, "%s %.3g m/s", heading, speed);
  }
  return text;
}

}  // namespace tpgx::forest
