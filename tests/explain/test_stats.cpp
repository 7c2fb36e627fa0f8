// Usage statistics: the counts add up along paths, the Boost.Graph structure is right, the
// distributions are well formed and the whole is deterministic.
#include <gtest/gtest.h>

#include <numeric>

#include "core/util/json_config.hpp"
#include "explain/stats.hpp"
#include "tests/explain/explain_testing.hpp"

namespace tpgx::explain {
namespace {

using explain_test::fixture_agent;
using explain_test::random_agent;
using explain_test::study_forest;

void expect_counts_add_up(const tpg::Agent& agent, std::uint32_t root, SeedRange seeds) {
  const UsageStats s = collect_stats(agent, study_forest(), seeds, root);
  EXPECT_EQ(s.episodes, seeds.count());
  EXPECT_EQ(s.outcomes[1] + s.outcomes[2] + s.outcomes[3], s.episodes);
  EXPECT_EQ(s.outcomes[0], 0u);
  std::vector<std::uint64_t> entering(agent.teams.size(), 0);
  std::uint64_t all_visits = 0;
  for (std::uint32_t t = 0; t < agent.teams.size(); ++t) {
    std::uint64_t wins = 0;
    for (std::uint32_t k = 0; k < agent.teams[t].edges.size(); ++k) {
      const std::uint64_t w = s.edge_wins[s.edge_first[t] + k];
      wins += w;
      const tpg::VertexRef dest = agent.teams[t].edges[k].destination;
      if (dest.is_team()) entering[dest.index] += w;
    }
    EXPECT_EQ(s.team_visits[t], wins) << "team " << t << ": visits = wins of its edges";
    all_visits += s.team_visits[t];
    if (!s.structure.reachable[t]) {
      EXPECT_EQ(s.team_visits[t], 0u);
    }
  }
  for (std::uint32_t t = 0; t < agent.teams.size(); ++t) {
    const bool is_root = s.root_vertex == tpg::VertexRef{tpg::VertexRef::kTeam, t};
    EXPECT_EQ(s.team_visits[t], is_root ? s.decisions : entering[t])
        << "team " << t << ": visits = wins of the edges entering it";
  }
  std::uint64_t decisions = 0, vertices = 0;
  for (std::size_t k = 0; k < s.path_length_histogram.size(); ++k) {
    decisions += s.path_length_histogram[k];
    vertices += k * s.path_length_histogram[k];
  }
  EXPECT_EQ(decisions, s.decisions);
  EXPECT_EQ(vertices, all_visits + s.decisions) << "each path: its teams and one action";
  for (std::uint32_t t : s.structure.dominator_teams)
    EXPECT_EQ(s.team_visits[t], s.decisions) << "every decision passes through dominator T" << t;
  EXPECT_EQ(s.visit_margin.count, all_visits);
  // Per-beam reads: each program execution counts once for every beam of its read set.
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  std::uint64_t expected_reads = 0, expected_win_reads = 0;
  for (std::uint32_t p = 0; p < compiled.programs.size(); ++p)
    expected_reads += s.program_executions[p] * compiled.programs[p].read_count;
  for (std::uint32_t e = 0; e < compiled.edges.size(); ++e)
    expected_win_reads += s.edge_wins[e] * compiled.programs[compiled.edges[e].program].read_count;
  EXPECT_EQ(
      std::accumulate(s.beam_reads_by_execution.begin(), s.beam_reads_by_execution.end(), 0ull),
      expected_reads);
  EXPECT_EQ(std::accumulate(s.beam_reads_by_win.begin(), s.beam_reads_by_win.end(), 0ull),
            expected_win_reads);
}

TEST(Stats, CountsAddUpForRandomAgents) {
  for (std::uint64_t a = 0; a < 6; ++a) expect_counts_add_up(random_agent(a), 0, {0, 9});
}

TEST(Stats, CountsAddUpForGegelatiAgents) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  expect_counts_add_up(fixture_agent("gegelati_best.dot"), 0, {0, 19});
  const tpg::Agent full = fixture_agent("gegelati_full.dot");
  for (std::uint32_t root = 0; root < full.roots.size(); root += 7)
    expect_counts_add_up(full, root, {0, 4});
}

TEST(Stats, StructureFromBoostGraph) {
  // T0 -> {T1, T2}, T1 -> T3, T2 -> T3, T3 -> actions; T4 unreachable from T0.
  tpg::Agent a;
  a.actions = {{0, "a0"}, {1, "a1"}};
  a.programs.push_back({{}, std::vector<double>(a.nb_constants, 0)});
  auto edge = [](std::uint32_t team) { return tpg::Edge{0, {tpg::VertexRef::kTeam, team}}; };
  const tpg::Edge to_action{0, {tpg::VertexRef::kAction, 0}},
      to_action1{0, {tpg::VertexRef::kAction, 1}};
  a.teams = {{{edge(1), edge(2)}},
             {{edge(3), to_action}},
             {{edge(3)}},
             {{to_action, to_action1}},
             {{edge(3)}}};
  a.roots = tpg::compute_roots(a);
  const GraphStructure s = analyse_structure(a, {tpg::VertexRef::kTeam, 0});
  EXPECT_EQ(s.reachable, (std::vector<char>{1, 1, 1, 1, 0}));
  EXPECT_EQ(s.unreachable_teams, (std::vector<std::uint32_t>{4}));
  EXPECT_EQ(s.depth, (std::vector<int>{0, 1, 1, 2, kUnreachable}));
  EXPECT_EQ(s.max_team_depth, 3);
  EXPECT_EQ(s.immediate_dominator, (std::vector<int>{kUnreachable, 0, 0, 0, kUnreachable}));
  EXPECT_EQ(s.dominator_teams, (std::vector<std::uint32_t>{0}));  // T1 -> A0 skips T3
  const GraphStructure from2 = analyse_structure(a, {tpg::VertexRef::kTeam, 2});
  EXPECT_EQ(from2.dominator_teams, (std::vector<std::uint32_t>{2, 3}));
  EXPECT_EQ(from2.max_team_depth, 2);
  const GraphStructure from_action = analyse_structure(a, {tpg::VertexRef::kAction, 1});
  EXPECT_EQ(from_action.unreachable_teams.size(), 5u);
  EXPECT_TRUE(from_action.dominator_teams.empty());
}

TEST(Stats, IsDeterministic) {
  const tpg::Agent agent = random_agent(3);
  const auto a = stats_to_json(agent, collect_stats(agent, study_forest(), {5, 9}, 0));
  const auto b = stats_to_json(agent, collect_stats(agent, study_forest(), {5, 9}, 0));
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(a["format"], kStatsFormatName);
  EXPECT_EQ(a["episodes"], 5);
}

TEST(Stats, NeverUsedListsAreAmongReachable) {
  const tpg::Agent agent = random_agent(5);
  const UsageStats s = collect_stats(agent, study_forest(), {0, 3}, 0);
  for (std::uint32_t t : s.never_visited_teams()) {
    EXPECT_TRUE(s.structure.reachable[t]);
    EXPECT_EQ(s.team_visits[t], 0u);
  }
  for (std::uint32_t e : s.never_winning_edges()) EXPECT_EQ(s.edge_wins[e], 0u);
  for (std::uint32_t p : s.never_executed_programs(agent)) EXPECT_EQ(s.program_executions[p], 0u);
}

TEST(Stats, DistributionQuantilesAndBins) {
  const Distribution d = summarise({0, 0.5, 2, 3, INFINITY, 1e-9, 150});
  EXPECT_EQ(d.count, 7u);
  EXPECT_EQ(d.zero_count, 1u);
  EXPECT_EQ(d.infinite_count, 1u);
  EXPECT_EQ(d.quantiles[0], 0);
  EXPECT_EQ(d.quantiles[3], 2);  // nearest rank: ceil(0.5 * 7) = 4th value
  EXPECT_EQ(d.quantiles[6], INFINITY);
  EXPECT_EQ(d.histogram[0], 1u);
  EXPECT_EQ(d.histogram[1], 1u);
  EXPECT_EQ(d.histogram[7], 1u);   // 0.5 in (1e-01, 1]
  EXPECT_EQ(d.histogram[8], 2u);   // 2 and 3 in (1, 1e+01]
  EXPECT_EQ(d.histogram[10], 1u);  // 150 in (1e+02, 1e+03]
  EXPECT_EQ(d.histogram[14], 1u);
  EXPECT_EQ(histogram_bin_label(8), "(1, 1e+01]");
  EXPECT_EQ(histogram_bin_label(7), "(1e-01, 1]");
}

TEST(Stats, SeedRanges) {
  EXPECT_EQ(parse_seed_range("3..7", "--seeds").count(), 5u);
  EXPECT_EQ(parse_seed_range("4", "--seeds").first, 4u);
  EXPECT_THROW(parse_seed_range("7..3", "--seeds"), ConfigError);
  EXPECT_THROW(parse_seed_range("a..b", "--seeds"), ConfigError);
  EXPECT_THROW(parse_seed_range("-1..3", "--seeds"), ConfigError);
}

}  // namespace
}  // namespace tpgx::explain
