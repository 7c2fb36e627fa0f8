#pragma once
// The 2D LiDAR: n beams from the UAV centre, beam i at 360 i / n degrees counter-clockwise from
// +x, each reporting the distance to the nearest tree or the range. Exact nearest hits, without
// testing every beam against every tree (see scan()).
#include <span>
#include <vector>

#include "core/forest/config.hpp"
#include "core/forest/forest.hpp"

namespace tpgx::forest {

class Lidar {
 public:
  explicit Lidar(const ForestConfig& config);

  // Writes the n beam distances (metres, in [0, range]) seen from (x, y) into out[0, n).
  // `trees` must be sorted by y with radii at most config.tree_radius_lim.max (as
  // generate_forest makes them).
  void scan(std::span<const Tree> trees, double x, double y, double* out) const;

  int beams() const { return static_cast<int>(dir_x_.size()); }
  double range() const { return range_; }
  // The unit direction of beam i.
  double dir_x(int i) const { return dir_x_[i]; }
  double dir_y(int i) const { return dir_y_[i]; }

 private:
  void scan_tree(const Tree& t, double x, double y, double* out) const;

  std::vector<double> dir_x_, dir_y_;
  double range_;
  double reach_;  // a tree centre farther than this (in y) cannot be seen
  double beams_per_radian_;
};

}  // namespace tpgx::forest
