// Counterfactual rollouts: every outcome equals an independent replay from the episode's start,
// the shortcuts (pruned agent, rejoining the recorded trajectory, shared rollouts) change no
// result, the thread count changes nothing, and the point of no return means what it says.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/tpg/agent_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/rng.hpp"
#include "explain/trace.hpp"
#include "explain/whatif.hpp"
#include "tests/explain/explain_testing.hpp"

namespace tpgx::explain {
namespace {

using explain_test::bundled;
using explain_test::bundled_env;
using explain_test::random_agent;
using explain_test::study_forest;

// The plainest computation there is: reset, replay the recorded actions up to k, take `a` for
// `hold` steps, then the (unpruned) agent to the end.
AlternativeOutcome replay_from_start(const tpg::Agent& agent, const EpisodeTrace& t,
                                     std::uint32_t k, int a, std::uint32_t hold) {
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  tpg::DecisionState state(compiled);
  forest::ForestEnv env(*t.config.forest());
  env.reset(t.seed);
  for (std::uint32_t j = 0; j < k; ++j) env.step(t.steps[j].action_id);
  for (std::uint32_t i = 0; i < hold && !env.done(); ++i) env.step(a);
  while (!env.done())
    env.step(tpg::decide(compiled, state, t.root_vertex, env.observation()).action_id);
  return {env.outcome(), static_cast<std::uint32_t>(env.steps()), env.y(), env.tpg_score()};
}

void expect_same(const WhatifResult& a, const WhatifResult& b, const std::string& what) {
  ASSERT_EQ(a.steps.size(), b.steps.size()) << what;
  for (std::size_t i = 0; i < a.steps.size(); ++i)
    ASSERT_EQ(a.steps[i], b.steps[i]) << what << ": step " << a.steps[i].step;
  EXPECT_EQ(a.critical, b.critical) << what;
  EXPECT_EQ(a.recorded, b.recorded) << what;
  const PointOfNoReturn &p = a.point_of_no_return, &q = b.point_of_no_return;
  EXPECT_EQ(p.applies, q.applies);
  EXPECT_EQ(p.found, q.found);
  EXPECT_EQ(p.step, q.step);
  EXPECT_EQ(p.last_rescue_step, q.last_rescue_step);
  EXPECT_EQ(p.rescue_action, q.rescue_action);
  EXPECT_EQ(p.last_goal_step, q.last_goal_step);
}

TEST(Whatif, OutcomesEqualAReplayFromTheStart) {
  int checked = 0;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const tpg::Agent agent = random_agent(seed);
    const EpisodeTrace t = trace_episode(agent, study_forest(), seed, 0);
    for (std::uint32_t hold : {1u, 4u}) {
      WhatifOptions o;
      o.hold = hold;
      o.last_step = 40;
      const WhatifResult r = whatif(agent, t, o);
      Rng rng(hash_seq({seed, hold}));
      for (const StepWhatif& s : r.steps) {
        for (int draw = 0; draw < 3; ++draw) {
          const int a = static_cast<int>(rng.below(s.alternatives.size()));
          EXPECT_EQ(s.alternatives[a], replay_from_start(agent, t, s.step, a, hold))
              << "seed " << seed << " step " << s.step << " action " << a << " hold " << hold;
          ++checked;
        }
        if (hold == 1) {  // the agent's own action is the recorded episode
          EXPECT_EQ(s.alternatives[s.agent_action], r.recorded) << "step " << s.step;
        }
      }
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(Whatif, ShortcutsChangeNoResult) {
  std::uint64_t rejoined = 0, shared = 0;
  auto compare = [&](const tpg::Agent& agent, const EpisodeTrace& t, std::uint32_t hold,
                     std::uint32_t last) {
    WhatifOptions fast, plain;
    fast.hold = plain.hold = hold;
    fast.last_step = plain.last_step = last;
    plain.shortcuts = false;
    const WhatifResult a = whatif(agent, t, fast), b = whatif(agent, t, plain);
    expect_same(a, b, "hold " + std::to_string(hold));
    EXPECT_EQ(b.counts.rejoined + b.counts.shared, 0u);
    EXPECT_LE(a.counts.simulated_steps, b.counts.simulated_steps);
    rejoined += a.counts.rejoined;
    shared += a.counts.shared;
  };
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const tpg::Agent agent = random_agent(seed);
    const EpisodeTrace t = trace_episode(agent, study_forest(), seed, 0);
    compare(agent, t, 1, 60);
    compare(agent, t, 3, 30);
  }
  // A trained agent (much pruning) on a dynamic forest (moving trees), a few steps.
  const tpg::Agent dynamic = bundled("dynamic.json");
  const EpisodeTrace t = trace_episode(dynamic, bundled_env("dynamic.json"), 4, 0);
  WhatifOptions fast, plain;
  fast.first_step = plain.first_step = t.steps.size() > 30 ? t.steps.size() - 30 : 0;
  plain.shortcuts = false;
  expect_same(whatif(dynamic, t, fast), whatif(dynamic, t, plain), "bundled dynamic agent");
  // The shortcuts were taken, so the comparison tested them.
  EXPECT_GT(rejoined, 0u);
  EXPECT_GT(shared, 0u);
}

TEST(Whatif, AnyThreadCountGivesTheSameResult) {
  const tpg::Agent agent = random_agent(2);
  const EpisodeTrace t = trace_episode(agent, study_forest(), 2, 0);
  WhatifOptions o;
  o.last_step = 80;
  const WhatifResult one = whatif(agent, t, o);
  for (int threads : {2, 3, 7}) {
    o.threads = threads;
    const WhatifResult many = whatif(agent, t, o);
    expect_same(one, many, std::to_string(threads) + " threads");
    EXPECT_EQ(one.counts.simulated_steps, many.counts.simulated_steps);
    EXPECT_EQ(whatif_to_json(t, one).dump(), whatif_to_json(t, many).dump());
  }
}

// The point of no return of every collision: each step before it that is a rescue has an
// alternative that, replayed from the start, avoids the collision; from it on, none does.
TEST(Whatif, PointOfNoReturnIsTheFirstStepWithoutRescue) {
  int collisions = 0;
  for (std::uint64_t seed = 0; seed < 16; ++seed) {
    const tpg::Agent agent = random_agent(seed);
    const EpisodeTrace t = trace_episode(agent, study_forest(), seed, 0);
    if (t.outcome != forest::Outcome::Collision || t.steps.size() > 300) continue;
    ++collisions;
    WhatifOptions o;
    o.threads = 2;
    const WhatifResult r = whatif(agent, t, o);
    const PointOfNoReturn& p = r.point_of_no_return;
    ASSERT_TRUE(p.applies);
    ASSERT_TRUE(p.found || p.last_step_rescuable) << "seed " << seed;
    const std::uint32_t from = p.found ? p.step : static_cast<std::uint32_t>(t.steps.size());
    for (const StepWhatif& s : r.steps)
      if (s.step >= from) {
        EXPECT_EQ(s.collisions, s.alternatives.size()) << "step " << s.step;
      }
    if (p.has_rescue) {
      EXPECT_EQ(p.last_rescue_step + 1, from);
      const AlternativeOutcome rescue =
          replay_from_start(agent, t, p.last_rescue_step, p.rescue_action, 1);
      EXPECT_NE(rescue.outcome, forest::Outcome::Collision) << "seed " << seed;
    } else {
      EXPECT_EQ(from, 0u);
    }
  }
  EXPECT_GT(collisions, 0) << "no collision episode among the random agents: nothing tested";
}

StepWhatif synthetic_step(std::uint32_t step, int goals, int truncations, int collisions) {
  StepWhatif s;
  s.step = step;
  for (int i = 0; i < goals; ++i) s.alternatives.push_back({forest::Outcome::Goal, 50, 22, 100});
  for (int i = 0; i < truncations; ++i)
    s.alternatives.push_back({forest::Outcome::Truncated, 1200, 5, -17});
  for (int i = 0; i < collisions; ++i)
    s.alternatives.push_back({forest::Outcome::Collision, 30, 3, -25});
  s.goals = goals;
  s.truncations = truncations;
  s.collisions = collisions;
  s.best_action = 0;
  return s;
}

TEST(Whatif, PointOfNoReturnCases) {
  const AlternativeOutcome crash{forest::Outcome::Collision, 30, 3, -25};
  // Rescuable at 0 and 2 (goal at 0 only), lost from 3: the point is 3, even with a gap at 1.
  std::vector<StepWhatif> steps{synthetic_step(0, 1, 0, 2), synthetic_step(1, 0, 0, 3),
                                synthetic_step(2, 0, 1, 2), synthetic_step(3, 0, 0, 3),
                                synthetic_step(4, 0, 0, 3)};
  PointOfNoReturn p = point_of_no_return(crash, steps, 4);
  EXPECT_TRUE(p.applies && p.found);
  EXPECT_EQ(p.step, 3u);
  EXPECT_EQ(p.last_rescue_step, 2u);
  EXPECT_EQ(p.last_goal_step, 0u);
  EXPECT_FALSE(p.at_or_before);
  // Nothing rescuable in a range starting at 3: the point is 3 or earlier.
  p = point_of_no_return(crash, {steps.begin() + 3, steps.end()}, 4);
  EXPECT_TRUE(p.found && p.at_or_before);
  EXPECT_EQ(p.step, 3u);
  EXPECT_FALSE(p.has_rescue);
  // A range ending while still rescuable: unknown.
  p = point_of_no_return(crash, {steps.begin(), steps.begin() + 3}, 4);
  EXPECT_FALSE(p.found || p.last_step_rescuable);
  // The last decision rescuable: no point of no return.
  steps.back() = synthetic_step(4, 0, 1, 2);
  p = point_of_no_return(crash, steps, 4);
  EXPECT_FALSE(p.found);
  EXPECT_TRUE(p.last_step_rescuable);
  // Not a collision: nothing to find.
  EXPECT_FALSE(point_of_no_return({forest::Outcome::Goal, 50, 22, 100}, steps, 4).applies);
}

TEST(Whatif, CriticalStepsAreOrderedByImportanceThenRegret) {
  std::vector<StepWhatif> steps(6);
  const double importance[] = {10, 125, 125, 0, 0, 0}, regret[] = {0, 0, 125, 0, 5, 0},
               spread[] = {0, 0, 0, 3, 3, 0};
  for (std::uint32_t i = 0; i < 6; ++i) {
    steps[i].step = i;
    steps[i].importance = importance[i];
    steps[i].regret = regret[i];
    steps[i].distance_spread = spread[i];
  }
  EXPECT_EQ(critical_steps(steps, 5), (std::vector<std::uint32_t>{2, 1, 0, 4, 3}));
}

TEST(Whatif, RejectsWrongInput) {
  const tpg::Agent agent = random_agent(1);
  const EpisodeTrace t = trace_episode(agent, study_forest(), 1, 0);
  WhatifOptions o;
  o.hold = 0;
  EXPECT_THROW(whatif(agent, t, o), ConfigError);
  o.hold = 1;
  o.first_step = static_cast<std::uint32_t>(t.steps.size());
  EXPECT_THROW(whatif(agent, t, o), ConfigError);
  // Another agent does not reproduce the trace.
  o.first_step = 0;
  EXPECT_THROW(whatif(random_agent(9), t, o), ConfigError);
}

}  // namespace
}  // namespace tpgx::explain
