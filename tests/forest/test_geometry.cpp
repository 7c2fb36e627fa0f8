// Ray-circle and rectangle-circle tests against hand-made cases and independent formulations.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/forest/geometry.hpp"
#include "core/util/rng.hpp"

namespace tpgx::forest {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(RayCircle, HitsHeadOnAtTheNearSurface) {
  EXPECT_EQ(ray_circle_distance(0, 0, 0, 1, 0, 5, 1, 10), 4.0);
  EXPECT_EQ(ray_circle_distance(1, 1, -1, 0, -4, 1, 0.5, 10), 4.5);
}

TEST(RayCircle, TangentRayTouches) { EXPECT_EQ(ray_circle_distance(0, 0, 0, 1, 1, 5, 1, 10), 5.0); }

TEST(RayCircle, MissesBesideAndBehind) {
  EXPECT_EQ(ray_circle_distance(0, 0, 0, 1, 2.5, 5, 1, 10), kInf);
  EXPECT_EQ(ray_circle_distance(0, 0, 0, 1, 0, -5, 1, 10), kInf);
}

TEST(RayCircle, RangeIsInclusive) {
  EXPECT_EQ(ray_circle_distance(0, 0, 0, 1, 0, 5, 1, 4), 4.0);
  EXPECT_EQ(ray_circle_distance(0, 0, 0, 1, 0, 5, 1, 3.999), kInf);
}

TEST(RayCircle, OriginInsideOrOnTheCircleGivesZero) {
  EXPECT_EQ(ray_circle_distance(0, 0, 1, 0, 0.5, 0, 1, 3), 0.0);
  EXPECT_EQ(ray_circle_distance(0, 0, -1, 0, 0.5, 0, 1, 3), 0.0);  // whatever the direction
  EXPECT_EQ(ray_circle_distance(0, 0, 1, 0, 1, 0, 1, 3), 0.0);     // on the surface
}

// Against the textbook root b - sqrt(b^2 - c) in long double.
TEST(RayCircle, AgreesWithTheQuadraticFormulaOnRandomCases) {
  Rng rng(11);
  int hits = 0;
  for (int k = 0; k < 200000; ++k) {
    const double ox = rng.uniform(-5, 5), oy = rng.uniform(-5, 5);
    const double angle = rng.uniform(0, 2 * std::numbers::pi);
    const double dx = std::cos(angle), dy = std::sin(angle);
    const double cx = rng.uniform(-5, 5), cy = rng.uniform(-5, 5), r = rng.uniform(0.1, 2);
    const double t = ray_circle_distance(ox, oy, dx, dy, cx, cy, r, 100);
    const long double fx = cx - ox, fy = cy - oy;
    const long double c = fx * fx + fy * fy - (long double)r * r;
    const long double b = fx * dx + fy * dy;
    const long double disc = b * b - c;
    if (c <= 0) {
      EXPECT_EQ(t, 0.0);
    } else if (b <= 0 || disc < 0) {
      EXPECT_EQ(t, kInf);
    } else {
      ++hits;
      EXPECT_NEAR(t, static_cast<double>(b - std::sqrt(disc)), 1e-9);
    }
  }
  EXPECT_GT(hits, 10000);
}

TEST(RectCircle, TouchingCountsAndAGapDoesNot) {
  // Body half sizes 0.125 x 0.25 at the origin; values exact in binary.
  EXPECT_TRUE(rect_circle_overlap(0, 0, 0.125, 0.25, 0.625, 0, 0.5));
  EXPECT_FALSE(rect_circle_overlap(0, 0, 0.125, 0.25, 0.625 + 1e-12, 0, 0.5));
  EXPECT_TRUE(rect_circle_overlap(0, 0, 0.125, 0.25, 0, -0.75, 0.5));
  // A corner: 0.75^2 + 1^2 = 1.25^2.
  EXPECT_TRUE(rect_circle_overlap(0, 0, 0.125, 0.25, 0.875, 1.25, 1.25));
  EXPECT_FALSE(rect_circle_overlap(0, 0, 0.125, 0.25, 0.875, 1.25, 1.2499));
}

// Fix 3: the study missed a circle containing the whole body.
TEST(RectCircle, ContainmentEitherWayOverlaps) {
  EXPECT_TRUE(rect_circle_overlap(1, 2, 0.1, 0.2, 1, 2, 5));          // circle contains the body
  EXPECT_TRUE(rect_circle_overlap(1, 2, 0.1, 0.2, 1.05, 2.1, 0.01));  // body contains the circle
}

// Against the Minkowski sum of the rectangle and the disc: two slabs and four corner discs.
TEST(RectCircle, AgreesWithTheMinkowskiFormulationOnRandomCases) {
  Rng rng(12);
  int overlaps = 0;
  for (int k = 0; k < 200000; ++k) {
    const double rx = rng.uniform(-2, 2), ry = rng.uniform(-2, 2);
    const double hw = rng.uniform(0.05, 1), hh = rng.uniform(0.05, 1);
    const double cx = rng.uniform(-3, 3), cy = rng.uniform(-3, 3), r = rng.uniform(0.05, 1.5);
    const double ax = std::fabs(cx - rx), ay = std::fabs(cy - ry);
    const double kx = ax - hw, ky = ay - hh;
    const bool expected =
        (ax <= hw && ay <= hh + r) || (ay <= hh && ax <= hw + r) || (kx * kx + ky * ky <= r * r);
    const bool got = rect_circle_overlap(rx, ry, hw, hh, cx, cy, r);
    EXPECT_EQ(got, expected) << rx << " " << ry << " " << hw << " " << hh << " " << cx << " " << cy
                             << " " << r;
    overlaps += got;
  }
  EXPECT_GT(overlaps, 10000);
}

}  // namespace
}  // namespace tpgx::forest
