// Forest generation: placement rules over many seeds, dynamic rows, determinism, tree motion.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/forest/forest.hpp"
#include "tests/forest/forest_testing.hpp"

namespace tpgx::forest {
namespace {

constexpr int kSeeds = 1000;

bool is_sorted_by_y(const std::vector<Tree>& trees) {
  return std::is_sorted(trees.begin(), trees.end(),
                        [](const Tree& a, const Tree& b) { return a.y < b.y; });
}

// Every rule of a static slot: ranges, the start exclusion circle, the spacing of every pair.
void expect_placement_rules(const ForestConfig& c, const std::vector<Tree>& trees) {
  ASSERT_TRUE(is_sorted_by_y(trees));
  for (std::size_t i = 0; i < trees.size(); ++i) {
    const Tree& t = trees[i];
    EXPECT_GE(t.r, c.tree_radius_lim.min);
    EXPECT_LT(t.r, c.tree_radius_lim.max);
    EXPECT_GE(t.x, c.x_lim.min);
    EXPECT_LT(t.x, c.x_lim.max);
    EXPECT_LE(t.y, c.y_lim.max);
    const double clear = t.r + kStartClearance;
    EXPECT_GE(t.x * t.x + t.y * t.y, clear * clear);
    if (t.vx == 0) {
      EXPECT_GE(t.y, c.y_lim.min);
      EXPECT_LT(t.y, c.y_static_limit);
    }
    for (std::size_t j = 0; j < i; ++j) {
      const Tree& u = trees[j];
      const double dx = t.x - u.x, dy = t.y - u.y, gap = t.r + u.r + c.min_tree_spare_distance;
      EXPECT_GE(dx * dx + dy * dy, gap * gap) << "trees " << j << " and " << i;
    }
  }
}

TEST(ForestGeneration, SameSeedSameForestOtherSeedOtherForest) {
  for (const ForestConfig& c : {forest_test::static50(), forest_test::dynamic()}) {
    EXPECT_EQ(generate_forest(c, 42), generate_forest(c, 42));
    EXPECT_NE(generate_forest(c, 42), generate_forest(c, 43));
    std::vector<Tree> reused = generate_forest(c, 7);
    generate_forest_into(c, 42, reused);
    EXPECT_EQ(reused, generate_forest(c, 42));
  }
}

TEST(ForestGeneration, Static50PlacesEveryTreeByTheRules) {
  const ForestConfig c = forest_test::static50();
  for (int seed = 0; seed < kSeeds; ++seed) {
    const auto trees = generate_forest(c, seed);
    EXPECT_EQ(trees.size(), 50u) << "seed " << seed;
    expect_placement_rules(c, trees);
  }
}

// The study reports about 99.6 of 100 trees placed on average.
TEST(ForestGeneration, Static100LeavesAFewSlotsEmpty) {
  const ForestConfig c = forest_test::static100();
  double placed = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const auto trees = generate_forest(c, seed);
    placed += static_cast<double>(trees.size());
    expect_placement_rules(c, trees);
  }
  EXPECT_NEAR(placed / kSeeds, 99.6, 0.15);
}

TEST(ForestGeneration, CrowdedAreaLeavesSlotsEmpty) {
  ForestConfig c;
  c.x_lim = {-3, 3};
  c.y_lim = {-2, 6};
  c.y_static_limit = 6;
  c.n_trees = 100;
  c.max_spawn_attempts = 5;
  for (int seed = 0; seed < 100; ++seed) {
    const auto trees = generate_forest(c, seed);
    EXPECT_LT(trees.size(), 40u);
    EXPECT_GT(trees.size(), 5u);
    expect_placement_rules(c, trees);
  }
}

TEST(ForestGeneration, EmptyForest) {
  ForestConfig c;
  c.n_trees = 0;
  EXPECT_TRUE(generate_forest(c, 3).empty());
}

// Rows of one moving tree each: inside the area (centre y <= y_max), clear of the static part and
// of each other, outside the exclusion circle (fix 4), speeds in [-max_tree_speed, max_tree_speed).
TEST(ForestGeneration, DynamicRows) {
  const ForestConfig c = forest_test::dynamic();
  double rows = 0, study_rows = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const auto trees = generate_forest(c, seed);
    expect_placement_rules(c, trees);
    const auto first_moving =
        std::find_if(trees.begin(), trees.end(), [](const Tree& t) { return t.vx != 0; });
    double top = c.y_lim.min;
    for (auto it = trees.begin(); it != first_moving; ++it) top = std::max(top, it->y + it->r);
    int n = 0;
    for (auto it = first_moving; it != trees.end(); ++it, ++n) {
      EXPECT_NE(it->vx, 0);
      EXPECT_GE(it->vx, -c.max_tree_speed);
      EXPECT_LT(it->vx, c.max_tree_speed);
      EXPECT_NEAR(it->y - it->r, top + c.min_tree_spare_distance, 1e-12);
      top = it->y + it->r;
    }
    EXPECT_GE(n, 5);
    rows += n;
    // The study would also have placed the next row, centre beyond y_max, when the last top is
    // still below y_max (the loop condition): counting it gives the study's ~8.5.
    study_rows += n + (top < c.y_lim.max ? 1 : 0);
  }
  EXPECT_NEAR(study_rows / kSeeds, 8.5, 0.1);
  EXPECT_NEAR(rows / kSeeds, 7.8, 0.1);
}

// With rows starting at y_min, the first rows would cross the exclusion circle: they start
// above it instead.
TEST(ForestGeneration, RowsNeverCrossTheStartExclusion) {
  ForestConfig c;
  c.n_trees = 0;
  c.y_static_limit = -1;
  for (int seed = 0; seed < 200; ++seed) {
    const auto trees = generate_forest(c, seed);
    ASSERT_FALSE(trees.empty());
    for (const Tree& t : trees) EXPECT_GE(std::abs(t.y), t.r + kStartClearance);
    EXPECT_EQ(trees.front().y, trees.front().r + kStartClearance);
  }
}

TEST(TreeMotion, MovesAndBouncesWithReflectedOvershoot) {
  const Interval x_lim{-10, 10};
  Tree t{9.95, 12, 0.5, 1};
  advance_tree(t, 0.1, x_lim);
  EXPECT_NEAR(t.x, 9.95, 1e-12);  // 10.05 reflected about 10
  EXPECT_EQ(t.vx, -1);
  advance_tree(t, 0.1, x_lim);
  EXPECT_NEAR(t.x, 9.85, 1e-12);
  Tree left{-9.9, 12, 0.5, -2.5};
  advance_tree(left, 0.1, x_lim);
  EXPECT_NEAR(left.x, -9.85, 1e-12);  // -10.15 reflected about -10
  EXPECT_EQ(left.vx, 2.5);
  Tree edge{10, 12, 0.5, 0};  // static: never moves
  advance_tree(edge, 0.1, x_lim);
  EXPECT_EQ(edge, (Tree{10, 12, 0.5, 0}));
}

TEST(TreeMotion, StaysInsideWithConstantSpeed) {
  const ForestConfig c = forest_test::dynamic();
  auto trees = generate_forest(c, 5);
  const auto initial = trees;
  for (int step = 0; step < 20000; ++step) {
    for (Tree& t : trees) advance_tree(t, c.sim_step, c.x_lim);
  }
  for (std::size_t i = 0; i < trees.size(); ++i) {
    EXPECT_GE(trees[i].x, c.x_lim.min);
    EXPECT_LE(trees[i].x, c.x_lim.max);
    EXPECT_EQ(std::abs(trees[i].vx), std::abs(initial[i].vx));
    EXPECT_EQ(trees[i].y, initial[i].y);
  }
}

}  // namespace
}  // namespace tpgx::forest
