// Pruning: interval bounds are sound, exact-tier agents decide exactly like the original on
// every observation tried (box edges included), verified-tier agents that pass are identical on
// their verification episodes, and a wrong removal is caught by verification.
#include <gtest/gtest.h>

#include <cmath>

#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/evolution/archive.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/util/rng.hpp"
#include "explain/interval_bounds.hpp"
#include "explain/prune.hpp"
#include "testkit/synthetic_agent.hpp"
#include "tests/common/fixtures.hpp"

namespace tpgx::explain {
namespace {

using testkit::make_cautious_agent;
using testkit::make_random_agent;
using testkit::RandomAgentOptions;

// Observations in [0, 1]^n: random values, exact 0.0 and 1.0 entries, and all-0 / all-1 corners.
std::vector<std::vector<double>> box_observations(int n, int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<double>> out;
  out.push_back(std::vector<double>(static_cast<std::size_t>(n), 0.0));
  out.push_back(std::vector<double>(static_cast<std::size_t>(n), 1.0));
  for (int i = 0; i < count; ++i) {
    std::vector<double> o(static_cast<std::size_t>(n));
    for (double& v : o) {
      const double k = rng.uniform01();
      v = k < 0.6 ? rng.uniform01() : k < 0.8 ? 1.0 : k < 0.95 ? 0.0 : std::nextafter(1.0, 0.0);
    }
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<tpg::Agent> test_agents() {
  std::vector<tpg::Agent> agents;
  for (std::uint64_t s = 1; s <= 30; ++s) {
    RandomAgentOptions o;
    o.teams = 3 + static_cast<int>(s % 6);
    o.max_lines = 12;
    agents.push_back(make_random_agent(s, o));
    o.every_instruction = true;  // min too
    agents.push_back(make_random_agent(1000 + s, o));
  }
  agents.push_back(make_cautious_agent());
  const auto dir = tpgx::testing::gegelati_fixture_dir();
  for (const char* name : {"gegelati_full.dot", "gegelati_best.dot", "gegelati_init.dot"})
    if (std::filesystem::exists(dir / name)) agents.push_back(tpg::import_gegelati_dot(dir / name));
  return agents;
}

TEST(IntervalBounds, SampledBidsNeverLeaveTheBounds) {
  std::size_t checked = 0;
  for (const tpg::Agent& a : test_agents()) {
    const auto obs = box_observations(a.observation_size, 300, 11);
    for (const tpg::Program& p : a.programs) {
      const BidInterval b = program_bid_bounds(a, p);
      for (double bid : tpg::program_bids(a, p, obs)) {
        ++checked;
        if (std::isnan(bid)) {
          ASSERT_TRUE(b.may_nan) << "NaN bid outside the bounds";
        } else {
          ASSERT_LE(b.lo, bid);
          ASSERT_GE(b.hi, bid);
        }
      }
    }
  }
  EXPECT_GT(checked, 100000u);
}

TEST(IntervalBounds, SingleValuesAreExact) {
  const BidInterval zero{0, 0, false};
  const BidInterval r = apply_interval(tpg::Opcode::ln, zero, zero);
  EXPECT_EQ(r.lo, -INFINITY);
  EXPECT_EQ(r.hi, -INFINITY);
  const BidInterval nan = apply_interval(tpg::Opcode::div, zero, zero);
  EXPECT_TRUE(nan.may_nan);
  EXPECT_FALSE(nan.has_value());
  EXPECT_EQ(nan.ranked_hi(), -INFINITY);
  const BidInterval unit{0, 1, false};
  const BidInterval q = apply_interval(tpg::Opcode::div, unit, unit);
  EXPECT_TRUE(q.may_nan);  // 0/0
}

TEST(PruneExact, DecidesExactlyLikeTheOriginal) {
  std::size_t removed_something = 0;
  for (const tpg::Agent& a : test_agents()) {
    const PruneResult r = prune_exact(a);
    ASSERT_EQ(r.agent.roots.size(), a.roots.size());
    if (measure(r.agent).edges < measure(a).edges || measure(r.agent).lines < measure(a).lines)
      ++removed_something;
    const tpg::CompiledAgent ca = tpg::compile_agent(a), cb = tpg::compile_agent(r.agent);
    tpg::DecisionState sa(ca), sb(cb);
    for (const auto& o : box_observations(a.observation_size, 400, 5))
      for (std::size_t root = 0; root < a.roots.size(); ++root)
        ASSERT_EQ(tpg::decide(ca, sa, a.roots[root], o.data()).action_id,
                  tpg::decide(cb, sb, r.agent.roots[root], o.data()).action_id)
            << "root " << root;
  }
  EXPECT_GT(removed_something, 0u);
}

forest::ForestConfig static50() {
  return forest::load_forest_config(std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json");
}

TEST(PruneVerified, PassingAgentIsIdenticalOnItsVerificationEpisodes) {
  const tpg::Agent a = make_cautious_agent();
  const PruneResult r = prune_verified(a, static50(), {0, 9}, {10, 19});
  ASSERT_TRUE(r.verification.has_value());
  EXPECT_FALSE(r.verification->divergence.has_value()) << prune_report_text(r);
  const Verification again = verify_same_decisions(a, 0, r.agent, 0, static50(), {10, 19});
  EXPECT_FALSE(again.divergence.has_value());
  EXPECT_GT(again.steps, 100u);
  EXPECT_EQ(r.agent.provenance["source_agent_hash"], tpg::agent_hash(a));
}

TEST(PruneVerified, AWrongRemovalIsCaught) {
  const tpg::Agent a = make_cautious_agent();
  const UsageStats stats = collect_stats(a, static50(), {0, 9}, 0);
  // Remove the root's most winning edge: the agent must now act differently somewhere.
  std::uint32_t best = 0;
  for (std::uint32_t e = 0; e < a.teams[a.roots[0].index].edges.size(); ++e)
    if (stats.edge_wins[stats.edge_first[a.roots[0].index] + e] >
        stats.edge_wins[stats.edge_first[a.roots[0].index] + best])
      best = e;
  const tpg::Agent wrong = remove_edges(a, {{a.roots[0].index, best}});
  const Verification v = verify_same_decisions(a, 0, wrong, 0, static50(), {0, 9});
  ASSERT_TRUE(v.divergence.has_value());
  EXPECT_NE(v.divergence->original_action, v.divergence->pruned_action);
  EXPECT_FALSE(v.divergence->original_bids.empty());
}

}  // namespace
}  // namespace tpgx::explain
