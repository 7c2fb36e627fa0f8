#pragma once
// The two exact geometric tests of the simulator. Inline: the LiDAR and the collision test call
// them in their inner loops.
#include <algorithm>
#include <cmath>
#include <limits>

namespace tpgx::forest {

// Distance t along the ray o + t d (d a unit vector) to the first point of the circle (c, r), if
// that t lies in [0, max_range]; +inf otherwise. An origin inside or on the circle gives 0.
inline double ray_circle_distance(double ox, double oy, double dx, double dy, double cx, double cy,
                                  double r, double max_range) {
  const double fx = cx - ox, fy = cy - oy;
  const double c = fx * fx + fy * fy - r * r;  // > 0 when the origin is outside
  if (c <= 0) return 0;
  const double b = fx * dx + fy * dy;  // projection of the centre on the ray
  if (b <= 0) return std::numeric_limits<double>::infinity();  // circle behind the origin
  const double disc = b * b - c;
  if (disc < 0) return std::numeric_limits<double>::infinity();  // ray passes beside it
  // c / (b + sqrt) equals b - sqrt(disc) without its cancellation when the origin is near the
  // surface.
  const double t = c / (b + std::sqrt(disc));
  return t <= max_range ? t : std::numeric_limits<double>::infinity();
}

// Whether the axis-aligned rectangle centred at (rx, ry) with half sizes (half_w, half_h) and the
// circle (cx, cy, r) share a point (touching counts). Exact for every relative position,
// including a circle containing the rectangle or the rectangle containing the centre.
inline bool rect_circle_overlap(double rx, double ry, double half_w, double half_h, double cx,
                                double cy, double r) {
  const double qx = std::clamp(cx, rx - half_w, rx + half_w);  // nearest rectangle point
  const double qy = std::clamp(cy, ry - half_h, ry + half_h);
  const double ex = cx - qx, ey = cy - qy;
  return ex * ex + ey * ey <= r * r;
}

}  // namespace tpgx::forest
