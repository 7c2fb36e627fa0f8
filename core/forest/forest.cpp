#include "core/forest/forest.hpp"

#include <algorithm>
#include <tuple>

#include "core/util/rng.hpp"

namespace tpgx::forest {
namespace {

bool too_close(double dx, double dy, double min_distance) {
  return dx * dx + dy * dy < min_distance * min_distance;
}

// A try is kept when it clears the start and every tree placed so far.
bool accepts(const std::vector<Tree>& placed, const Tree& t, double spare) {
  if (too_close(t.x, t.y, t.r + kStartClearance)) return false;
  for (const Tree& p : placed) {
    if (too_close(t.x - p.x, t.y - p.y, t.r + p.r + spare)) return false;
  }
  return true;
}

void place_static_trees(const ForestConfig& c, Rng& rng, std::vector<Tree>& out) {
  for (int slot = 0; slot < c.n_trees; ++slot) {
    for (int attempt = 0; attempt < c.max_spawn_attempts; ++attempt) {
      Tree t{};
      t.x = rng.uniform(c.x_lim.min, c.x_lim.max);
      t.y = rng.uniform(c.y_lim.min, c.y_static_limit);
      t.r = rng.uniform(c.tree_radius_lim.min, c.tree_radius_lim.max);
      if (accepts(out, t, c.min_tree_spare_distance)) {
        out.push_back(t);
        break;
      }
    }
  }
}

// One moving tree per row above the static part, each row 'spare' above the previous top. Unlike
// the study (fix 4) a row keeps its centre inside the area and never crosses the start's
// exclusion circle, whatever x the tree reaches while moving.
void place_moving_rows(const ForestConfig& c, Rng& rng, std::vector<Tree>& out) {
  double top = c.y_lim.min;
  for (const Tree& t : out) top = std::max(top, t.y + t.r);
  while (top < c.y_lim.max) {
    Tree t{};
    t.r = rng.uniform(c.tree_radius_lim.min, c.tree_radius_lim.max);
    t.x = rng.uniform(c.x_lim.min, c.x_lim.max);
    t.vx = rng.uniform(-c.max_tree_speed, c.max_tree_speed);
    t.y = top + t.r + c.min_tree_spare_distance;
    const double clearance = t.r + kStartClearance;
    if (t.y > -clearance && t.y < clearance) t.y = clearance;
    if (t.y > c.y_lim.max) break;
    out.push_back(t);
    top = t.y + t.r;
  }
}

}  // namespace

void generate_forest_into(const ForestConfig& config, std::uint64_t seed, std::vector<Tree>& out) {
  out.clear();
  Rng rng(seed);
  place_static_trees(config, rng, out);
  // Sorted by y so that the LiDAR finds the trees near the UAV by binary search.
  std::sort(out.begin(), out.end(), [](const Tree& a, const Tree& b) {
    return std::tie(a.y, a.x, a.r) < std::tie(b.y, b.x, b.r);
  });
  if (config.is_dynamic()) place_moving_rows(config, rng, out);
}

std::vector<Tree> generate_forest(const ForestConfig& config, std::uint64_t seed) {
  std::vector<Tree> trees;
  generate_forest_into(config, seed, trees);
  return trees;
}

}  // namespace tpgx::forest
