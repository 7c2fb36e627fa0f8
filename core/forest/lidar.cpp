#include "core/forest/lidar.hpp"

#include <cmath>
#include <numbers>

#include "core/forest/geometry.hpp"

namespace tpgx::forest {
namespace {

// Relative slack on the culling distances: a tree is skipped only when the exact ray test could
// not return a hit within range even after rounding.
constexpr double kCullSlack = 1e-9;

}  // namespace

Lidar::Lidar(const ForestConfig& config)
    : dir_x_(config.n_lidar_beams),
      dir_y_(config.n_lidar_beams),
      range_(config.lidar_range),
      reach_((config.lidar_range + config.tree_radius_lim.max) * (1 + kCullSlack)),
      beams_per_radian_(config.n_lidar_beams / (2 * std::numbers::pi)) {
  const int n = config.n_lidar_beams;
  for (int i = 0; i < n; ++i) {
    // Quarter turns exactly on the axes, so the forward beam sees a tree ahead at its exact
    // distance.
    if (4 * i % n == 0) {
      static constexpr double kAxisX[] = {1, 0, -1, 0}, kAxisY[] = {0, 1, 0, -1};
      dir_x_[i] = kAxisX[4 * i / n];
      dir_y_[i] = kAxisY[4 * i / n];
    } else {
      const double angle = 2 * std::numbers::pi * i / n;
      dir_x_[i] = std::cos(angle);
      dir_y_[i] = std::sin(angle);
    }
  }
}

void Lidar::scan(std::span<const Tree> trees, double x, double y, double* out) const {
  const int n = beams();
  for (int i = 0; i < n; ++i) out[i] = range_;
  for (const Tree& t : trees_in_band(trees, y - reach_, y + reach_)) scan_tree(t, x, y, out);
}

// Only the beams within the tree's angular extent atan2 +- asin(r / d), widened by one beam each
// side against rounding, are tested; the exact ray test decides each of them.
void Lidar::scan_tree(const Tree& t, double x, double y, double* out) const {
  const double fx = t.x - x, fy = t.y - y;
  const double d2 = fx * fx + fy * fy;
  const double seen = (range_ + t.r) * (1 + kCullSlack);
  if (d2 > seen * seen) return;
  const int n = beams();
  int first = 0, count = n;  // inside the circle every beam reads 0: test them all
  if (d2 > t.r * t.r) {
    const double centre = std::atan2(fy, fx);
    const double half = std::asin(t.r / std::sqrt(d2));
    const int lo = static_cast<int>(std::floor((centre - half) * beams_per_radian_)) - 1;
    const int hi = static_cast<int>(std::ceil((centre + half) * beams_per_radian_)) + 1;
    if (hi - lo + 1 < n) {
      first = ((lo % n) + n) % n;
      count = hi - lo + 1;
    }
  }
  for (int k = 0, i = first; k < count; ++k) {
    const double hit = ray_circle_distance(x, y, dir_x_[i], dir_y_[i], t.x, t.y, t.r, range_);
    if (hit < out[i]) out[i] = hit;
    if (++i == n) i = 0;
  }
}

}  // namespace tpgx::forest
