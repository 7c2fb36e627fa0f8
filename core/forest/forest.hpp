#pragma once
// Forest generation: the trees of an episode as a pure function of (config, seed).
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "core/forest/config.hpp"

namespace tpgx::forest {

struct Tree {
  double x, y, r, vx;  // centre (m), radius (m), horizontal speed (m/s; 0 for a static tree)
  bool operator==(const Tree&) const = default;
};

// Clearance around the start: a tree centre closer than r + kStartClearance to the origin is
// rejected (the study's 1 m exclusion circle).
inline constexpr double kStartClearance = 1.0;

// The forest of `seed`: static trees sorted by increasing y (then x), then the moving rows from
// bottom to top, so the whole list is sorted by y (moving trees never change y). Draws from
// tpgx::Rng(seed) in a fixed order: per static slot and try x, y, r; then per row r, x, vx.
std::vector<Tree> generate_forest(const ForestConfig& config, std::uint64_t seed);
// The same into `out` (cleared first), reusing its capacity: no allocation once it is large enough.
void generate_forest_into(const ForestConfig& config, std::uint64_t seed, std::vector<Tree>& out);

// The trees of a y-sorted list whose centre y lies in [y_lo, y_hi], found by binary search.
inline std::span<const Tree> trees_in_band(std::span<const Tree> sorted, double y_lo, double y_hi) {
  const auto below = [](const Tree& t, double y) { return t.y < y; };
  const auto first = std::lower_bound(sorted.begin(), sorted.end(), y_lo, below);
  const auto last =
      std::lower_bound(first, sorted.end(), y_hi, [](const Tree& t, double y) { return t.y <= y; });
  return {first, last};
}

// One time step of a moving tree: x += vx dt; a centre that leaves [x_lim.min, x_lim.max] is
// reflected back by its overshoot and its speed changes sign. Static trees (vx == 0) stay.
inline void advance_tree(Tree& tree, double dt, const Interval& x_lim) {
  tree.x += tree.vx * dt;
  if (tree.x > x_lim.max) {
    tree.x = 2 * x_lim.max - tree.x;
    tree.vx = -tree.vx;
  } else if (tree.x < x_lim.min) {
    tree.x = 2 * x_lim.min - tree.x;
    tree.vx = -tree.vx;
  }
}

}  // namespace tpgx::forest
