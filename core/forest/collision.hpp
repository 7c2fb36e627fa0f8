#pragma once
// The termination tests: the UAV body against the trees, the UAV centre against the area.
#include <span>

#include "core/forest/config.hpp"
#include "core/forest/forest.hpp"
#include "core/forest/geometry.hpp"

namespace tpgx::forest {

// Whether the body rectangle centred at (x, y) overlaps or touches a tree. `trees` sorted by y
// with radii at most config.tree_radius_lim.max.
inline bool body_hits_tree(const ForestConfig& c, std::span<const Tree> trees, double x, double y) {
  const double half_w = c.drone_width / 2, half_h = c.drone_height / 2;
  // Slack so that rounding in the band bounds can never drop a touching tree.
  const double reach = (half_h + c.tree_radius_lim.max) * (1 + 1e-9);
  for (const Tree& t : trees_in_band(trees, y - reach, y + reach)) {
    if (rect_circle_overlap(x, y, half_w, half_h, t.x, t.y, t.r)) return true;
  }
  return false;
}

// The centre has left the area (its boundary still counts as inside).
inline bool outside_area(const ForestConfig& c, double x, double y) {
  return x < c.x_lim.min || x > c.x_lim.max || y < c.y_lim.min || y > c.y_lim.max;
}

}  // namespace tpgx::forest
