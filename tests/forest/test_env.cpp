// ForestEnv: construction, step order, termination, rewards, determinism, independence.
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/forest/collision.hpp"
#include "core/forest/env.hpp"
#include "tests/forest/forest_testing.hpp"

namespace tpgx::forest {
namespace {

constexpr int kFwdFull = 9, kFwdSlow = 0, kBackSlow = 20, kBackFull = 29;

void expect_scan_matches_trees(const ForestEnv& env) {
  const Lidar lidar(env.config());
  const auto expected = forest_test::brute_force_scan(lidar, env.trees(), env.x(), env.y());
  for (int i = 0; i < env.config().n_lidar_beams; ++i) {
    ASSERT_EQ(env.lidar_distances()[i], expected[i]) << "beam " << i;
    ASSERT_EQ(env.observation()[i], expected[i] / env.config().lidar_range) << "beam " << i;
  }
}

// Fix 5: the first forest is seed 0's and its scan is real.
TEST(ForestEnv, ValidFromConstruction) {
  const ForestEnv env(forest_test::static100());
  EXPECT_EQ(env.seed(), 0u);
  EXPECT_EQ(env.trees(), generate_forest(env.config(), 0));
  EXPECT_EQ(env.steps(), 0);
  EXPECT_EQ(env.outcome(), Outcome::Running);
  EXPECT_FALSE(env.done());
  EXPECT_EQ(env.x(), 0);
  EXPECT_EQ(env.y(), 0);
  EXPECT_EQ(env.last_ppo_reward(), 0);
  EXPECT_EQ(env.tpg_score(), -22);
  expect_scan_matches_trees(env);
}

TEST(ForestEnv, ResetGivesTheSeedsForestAtRest) {
  ForestEnv env(forest_test::dynamic());
  for (int k = 0; k < 30; ++k) env.step(kFwdFull);
  env.reset(17);
  EXPECT_EQ(env.seed(), 17u);
  EXPECT_EQ(env.trees(), generate_forest(env.config(), 17));
  EXPECT_EQ(env.steps(), 0);
  EXPECT_EQ(env.time(), 0);
  EXPECT_EQ(env.vy(), 0);
  EXPECT_EQ(env.y(), 0);
  expect_scan_matches_trees(env);
}

TEST(ForestEnv, StepMovesTheUavAndTheTreesThenScans) {
  ForestEnv env(forest_test::dynamic());
  env.reset(3);
  const auto before = env.trees();
  ASSERT_EQ(env.step(kFwdFull), Outcome::Running);
  EXPECT_NEAR(env.vy(), 0.06, 1e-15);
  EXPECT_NEAR(env.y(), 0.006, 1e-15);
  EXPECT_EQ(env.steps(), 1);
  EXPECT_NEAR(env.time(), 0.1, 1e-15);
  int moved = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    Tree expected = before[i];
    advance_tree(expected, 0.1, env.config().x_lim);
    EXPECT_EQ(env.trees()[i], expected);
    moved += expected.x != before[i].x;
  }
  EXPECT_GE(moved, 5);
  for (int k = 0; k < 200 && !env.done(); ++k) {
    env.step(k % 40);
    expect_scan_matches_trees(env);
  }
}

// No trees, one step of 3 m forward: out of the area (y_max 2.5) and past the goal (0.5) at once.
TEST(ForestEnv, CollisionBeatsGoal) {
  ForestConfig c;
  c.n_trees = 0;
  c.sim_step = 3;
  c.max_acceleration = 1e6;
  c.y_lim = {-2, 2.5};
  c.y_static_limit = 2.5;
  ForestEnv env(c);
  EXPECT_EQ(env.step(kFwdFull), Outcome::Collision);
  EXPECT_EQ(env.tpg_score(), -25);
  EXPECT_EQ(env.last_ppo_reward(), -25);
  c.y_lim.max = c.y_static_limit = 3.5;  // the same step now stays inside: goal
  ForestEnv inside(c);
  EXPECT_EQ(inside.step(kFwdFull), Outcome::Goal);
  EXPECT_EQ(inside.tpg_score(), 100);
  EXPECT_EQ(inside.last_ppo_reward(), 100);
}

// TpgScore::kProgress: a crash still counts the progress made, 5 m less; goal and truncation as
// the study's.
TEST(ForestEnv, ProgressScoreCountsHowFarACrashGot) {
  ForestConfig c = forest_test::static50();
  ForestEnv study(c);
  c.tpg_score = TpgScore::kProgress;
  ForestEnv progress(c);
  int collisions = 0, goals = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    study.reset(seed);
    progress.reset(seed);
    while (!study.done()) {
      ASSERT_EQ(study.step(kFwdFull), progress.step(kFwdFull));
      ASSERT_EQ(study.y(), progress.y());
    }
    if (progress.outcome() == Outcome::Collision) {
      ++collisions;
      EXPECT_EQ(progress.tpg_score(), progress.y() - c.goal_y() - kProgressCollisionPenalty);
      EXPECT_EQ(study.tpg_score(), kCollisionReward);
    } else {
      ++goals;
      EXPECT_EQ(progress.tpg_score(), kGoalReward);
      EXPECT_EQ(study.tpg_score(), kGoalReward);
    }
  }
  EXPECT_GT(collisions, 30);
  EXPECT_GT(goals, 0);
  progress.reset(0);
  EXPECT_EQ(progress.tpg_score(), -22);  // at the start: the study's progress score
}

TEST(ForestEnv, LeavingTheAreaSidewaysIsACollision) {
  ForestConfig c;
  c.n_trees = 0;
  ForestEnv env(c);
  int steps = 0;
  while (env.step(30 + 9) == Outcome::Running) ++steps;  // right at full speed
  EXPECT_EQ(env.outcome(), Outcome::Collision);
  EXPECT_GT(env.x(), 10);
  EXPECT_GT(steps, 100);
}

// Flying straight ahead through many forests: every episode ends at the first step whose body
// touches a tree, or at the goal.
TEST(ForestEnv, CollisionIsDetectedAtFirstContact) {
  const ForestConfig c = forest_test::static50();
  ForestEnv env(c);
  int collisions = 0, goals = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    env.reset(seed);
    while (!env.done()) {
      EXPECT_FALSE(body_hits_tree(c, env.trees(), env.x(), env.y()));
      env.step(kFwdFull);
    }
    const bool touching = body_hits_tree(c, env.trees(), env.x(), env.y());
    if (env.outcome() == Outcome::Collision) {
      ++collisions;
      EXPECT_TRUE(touching) << "seed " << seed;
      EXPECT_EQ(env.tpg_score(), -25);
    } else {
      ASSERT_EQ(env.outcome(), Outcome::Goal) << "seed " << seed;
      ++goals;
      EXPECT_FALSE(touching);
      EXPECT_GE(env.y(), 22);
      EXPECT_EQ(env.tpg_score(), 100);
    }
  }
  EXPECT_GT(collisions, 150);
  EXPECT_GT(goals, 5);
}

// Hovering at the start runs into the 1200-step limit: velocities 0.06, 0, -0.06, 0 bring the
// UAV back every four steps.
TEST(ForestEnv, TruncatesAtMaxSteps) {
  constexpr int kHover[] = {kFwdSlow, kBackSlow, kBackSlow, kFwdSlow};
  ForestEnv env(forest_test::static50());
  for (int k = 0; k < 1199; ++k) ASSERT_EQ(env.step(kHover[k % 4]), Outcome::Running) << k;
  EXPECT_EQ(env.step(kHover[1199 % 4]), Outcome::Truncated);
  EXPECT_NEAR(env.y(), 0, 1e-12);
  EXPECT_TRUE(env.done());
  EXPECT_EQ(env.steps(), 1200);
  EXPECT_NEAR(env.time(), 120, 1e-9);
  EXPECT_EQ(env.tpg_score(), env.y() - 22);
  EXPECT_STREQ(outcome_name(env.outcome()), "truncation");
  EXPECT_THROW(env.step(kFwdSlow), std::logic_error);

  ForestConfig short_episodes;
  short_episodes.max_steps = 5;
  ForestEnv five(short_episodes);
  for (int k = 0; k < 4; ++k) five.step(kFwdSlow);
  EXPECT_EQ(five.step(kFwdSlow), Outcome::Truncated);
}

TEST(ForestEnv, PpoRewardIsDyDoubledWhenNegative) {
  ForestConfig c;
  c.n_trees = 0;
  ForestEnv env(c);
  double y = env.y();
  env.step(kFwdFull);
  EXPECT_GT(env.last_ppo_reward(), 0);
  EXPECT_EQ(env.last_ppo_reward(), env.y() - y);
  for (int k = 0; k < 3; ++k) env.step(kBackFull);  // turning round
  for (int k = 0; k < 10; ++k) {
    y = env.y();
    env.step(kBackFull);
    const double dy = env.y() - y;
    EXPECT_EQ(env.last_ppo_reward(), dy < 0 ? 2 * dy : dy);
  }
  EXPECT_LT(env.last_ppo_reward(), 0);
  EXPECT_EQ(env.tpg_score(), env.y() - 22);
}

TEST(ForestEnv, InvalidActionThrows) {
  ForestEnv env(forest_test::static50());
  EXPECT_THROW(env.step(-1), std::out_of_range);
  EXPECT_THROW(env.step(40), std::out_of_range);
  EXPECT_EQ(env.steps(), 0);
}

TEST(ForestEnv, OutcomeNames) {
  EXPECT_STREQ(outcome_name(Outcome::Running), "running");
  EXPECT_STREQ(outcome_name(Outcome::Collision), "collision");
  EXPECT_STREQ(outcome_name(Outcome::Goal), "goal");
  EXPECT_STREQ(outcome_name(Outcome::Truncated), "truncation");
}

struct Trace {
  std::vector<double> values;
  void record(const ForestEnv& env) {
    values.insert(values.end(), {env.x(), env.y(), env.vx(), env.vy(), env.last_ppo_reward()});
    values.insert(values.end(), env.observation(), env.observation() + env.config().n_lidar_beams);
    for (const Tree& t : env.trees()) values.push_back(t.x);
  }
};

int scripted_action(int k) { return (k * 7 + k / 13) % 40; }

Trace run_alone(const ForestConfig& c, std::uint64_t seed, int steps) {
  ForestEnv env(c);
  env.reset(seed);
  Trace trace;
  for (int k = 0; k < steps && !env.done(); ++k) {
    env.step(scripted_action(k));
    trace.record(env);
  }
  return trace;
}

// An episode is a pure function of (config, seed, actions), and two environments stepped in
// turn give what each gives alone.
TEST(ForestEnv, EpisodesAreDeterministicAndIndependent) {
  const ForestConfig c = forest_test::dynamic();
  const Trace a_alone = run_alone(c, 11, 400), b_alone = run_alone(c, 12, 400);
  EXPECT_EQ(run_alone(c, 11, 400).values, a_alone.values);
  ForestEnv a(c), b(c);
  a.reset(11);
  b.reset(12);
  Trace a_trace, b_trace;
  for (int k = 0; k < 400; ++k) {
    if (!a.done()) {
      a.step(scripted_action(k));
      a_trace.record(a);
    }
    if (!b.done()) {
      b.step(scripted_action(k));
      b_trace.record(b);
    }
  }
  EXPECT_EQ(a_trace.values, a_alone.values);
  EXPECT_EQ(b_trace.values, b_alone.values);
  EXPECT_NE(a_alone.values, b_alone.values);
}

}  // namespace
}  // namespace tpgx::forest
