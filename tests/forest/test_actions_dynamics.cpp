// The action table and labels, and the UAV's acceleration and speed clamps.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/forest/actions.hpp"
#include "core/forest/dynamics.hpp"

namespace tpgx::forest {
namespace {

void expect_velocity(const ForestConfig& c, int action, double vx, double vy) {
  const ActionVelocity v = action_velocity(c, action);
  EXPECT_EQ(v.vx, vx) << "action " << action;
  EXPECT_EQ(v.vy, vy) << "action " << action;
}

TEST(Actions, StudysFortyActions) {
  const ForestConfig c;
  expect_velocity(c, 0, 0, 0.1);
  expect_velocity(c, 5, 0, 0.6);
  expect_velocity(c, 9, 0, 1.0);
  expect_velocity(c, 10, -0.1, 0);
  expect_velocity(c, 19, -1.0, 0);
  expect_velocity(c, 20, 0, -0.1);
  expect_velocity(c, 29, 0, -1.0);
  expect_velocity(c, 32, 0.3, 0);
  expect_velocity(c, 39, 1.0, 0);
}

TEST(Actions, Labels) {
  const ForestConfig c;
  EXPECT_EQ(action_label(c, 5), "fwd 0.6 m/s");
  EXPECT_EQ(action_label(c, 19), "left 1.0 m/s");
  EXPECT_EQ(action_label(c, 20), "back 0.1 m/s");
  EXPECT_EQ(action_label(c, 32), "right 0.3 m/s");
}

TEST(Actions, GeneraliseToOtherCounts) {
  ForestConfig c;
  c.nb_actions = 8;  // two speeds per axis
  expect_velocity(c, 0, 0, 0.5);
  expect_velocity(c, 3, -1.0, 0);
  EXPECT_EQ(action_label(c, 7), "right 1.0 m/s");
  c.nb_actions = 24;
  c.nb_directions = 8;                             // headings every 45 degrees, three speeds
  const ActionVelocity v = action_velocity(c, 3);  // forward-left, 1/3 m/s
  EXPECT_NEAR(v.vx, -std::sqrt(0.5) / 3, 1e-15);
  EXPECT_NEAR(v.vy, std::sqrt(0.5) / 3, 1e-15);
  EXPECT_EQ(action_label(c, 3), "45 deg 0.333 m/s");
  EXPECT_EQ(action_label(c, 6), "left 0.333 m/s");
  EXPECT_EQ(action_label(c, 8), "left 1.0 m/s");
}

TEST(Actions, OutOfRangeThrows) {
  const ForestConfig c;
  EXPECT_THROW(action_velocity(c, -1), std::out_of_range);
  EXPECT_THROW(action_velocity(c, 40), std::out_of_range);
  EXPECT_THROW(action_label(c, 40), std::out_of_range);
}

TEST(Dynamics, AccelerationIsClampedFromRest) {
  const ForestConfig c;
  UavState s;
  advance_uav(s, 0, 1.0, c);  // full speed forward
  EXPECT_NEAR(s.vy, 0.06, 1e-15);
  EXPECT_NEAR(s.y, 0.006, 1e-15);
  EXPECT_EQ(s.vx, 0);
  EXPECT_EQ(s.x, 0);
  for (int k = 0; k < 30; ++k) advance_uav(s, 0, 1.0, c);
  EXPECT_NEAR(s.vy, 1.0, 1e-12);  // reached after 17 steps, never beyond
}

TEST(Dynamics, SmallCorrectionsAreReachedInOneStep) {
  const ForestConfig c;
  UavState s{0, 0, 0.5, 0.5};
  advance_uav(s, 0.52, 0.48, c);  // within a_max dt = 0.06 of the current velocity
  EXPECT_NEAR(s.vx, 0.52, 1e-12);
  EXPECT_NEAR(s.vy, 0.48, 1e-12);
}

// Fix 2: the current velocity is clamped, and a command above max_speed still respects a_max.
TEST(Dynamics, SpeedIsClampedAndCommandsAboveItStillAccelerateGently) {
  double v = 0, p = 0;
  advance_axis(5, v, p, 0.1, 1e6, 1);  // huge acceleration: only the speed clamp stops it
  EXPECT_EQ(v, 1);
  EXPECT_NEAR(p, 0.1, 1e-15);
  v = 0;
  advance_axis(5, v, p, 0.1, 0.6, 1);
  EXPECT_NEAR(v, 0.06, 1e-15);
  v = -3;  // faster than allowed (it cannot happen in an episode): clamped at once
  advance_axis(-3, v, p, 0.1, 0.6, 1);
  EXPECT_EQ(v, -1);
}

}  // namespace
}  // namespace tpgx::forest
