// The archive (add, is_unique in both bid comparisons), Population::remove_teams, the removal
// and best-root rules of both rule sets, and how an episode feeds the archive in each.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/tpg/evolution/archive.hpp"
#include "core/tpg/evolution/evaluation_episode.hpp"
#include "core/tpg/evolution/population.hpp"
#include "core/tpg/evolution/selection_rules.hpp"
#include "tests/tpg/evolution_testing.hpp"

namespace tpgx::tpg {
namespace {

using testing::expect_frequencies;

constexpr std::uint8_t kMinus = 0, kAddOp = 1, kDiv = 3, kLn = 6;

Program one_line(std::uint8_t instruction, Operand a, Operand b = {}) {
  Line line;
  line.instruction = instruction;
  line.destination = 0;
  line.operands[0] = a;
  line.operands[1] = b;
  return {{line}, {1, 2, 3, 4, 5}};
}

std::vector<std::vector<double>> observations(int n) {
  std::vector<std::vector<double>> out;
  for (int o = 0; o < n; ++o) {
    std::vector<double> obs(72);
    for (int k = 0; k < 72; ++k) obs[static_cast<std::size_t>(k)] = 0.01 * (o + 1) * (k + 1);
    out.push_back(obs);
  }
  return out;
}

// An archive of `programs` (uids 1, 2, ...) with their bids on the observations.
Archive archive_of(const std::vector<Program>& programs, int nb_observations) {
  const Agent shape = testing::study_shape();
  const auto obs = observations(nb_observations);
  std::vector<ArchiveRecord> records;
  for (std::size_t p = 0; p < programs.size(); ++p) {
    const std::vector<double> bids = program_bids(shape, programs[p], obs);
    for (std::uint32_t o = 0; o < obs.size(); ++o) records.push_back({o, p + 1, bids[o]});
  }
  Archive archive(1000);
  archive.add(obs, records);
  return archive;
}

TEST(Archive, AddKeepsTheNewestRecordsAndTheirObservations) {
  Archive archive(3);
  archive.add(observations(2), {{0, 1, 0.5}, {1, 2, 0.25}});
  archive.add(observations(3), {{0, 3, 1.0}, {2, 4, 2.0}});
  ASSERT_EQ(archive.size(), 3u);
  EXPECT_EQ(archive.records()[0].program_uid, 2u);
  EXPECT_EQ(archive.records()[2].program_uid, 4u);
  // Observations no record uses are dropped, the others renumbered in order.
  EXPECT_EQ(archive.observations().size(), 3u);
  EXPECT_EQ(archive.observations()[archive.records()[2].observation], observations(3)[2]);
  Archive off(0);
  off.add(observations(2), {{0, 1, 0.5}});
  EXPECT_EQ(off.size(), 0u);
  EXPECT_TRUE(off.is_unique(testing::study_shape(), one_line(kAddOp, {kObservation, 1})));
}

// Both comparisons: a copy is not unique, a program differing by more than the tolerance on one
// archived observation is, one within the tolerance is not; a program is a duplicate only when
// it matches every record of one archived program.
TEST(Archive, UniquenessWithinTheTolerance) {
  const Agent shape = testing::study_shape();
  const Program archived = one_line(kAddOp, {kObservation, 1}, {kObservation, 2});
  const Archive archive = archive_of({archived}, 3);
  for (const BidMatch match : {BidMatch::kNonFiniteAlike, BidMatch::kGegelati}) {
    EXPECT_FALSE(archive.is_unique(shape, archived, 1e-4, match));
    // The same line twice bids the same; obs[3] instead of obs[2] bids 0.01 * (o + 1) more
    // (observation o holds 0.01 * (o + 1) * (k + 1) at k).
    Program plus_small = one_line(kAddOp, {kObservation, 1}, {kObservation, 2});
    plus_small.lines.push_back(plus_small.lines[0]);
    EXPECT_FALSE(archive.is_unique(shape, plus_small, 1e-4, match)) << "same bids";
    const Program shifted = one_line(kAddOp, {kObservation, 1}, {kObservation, 3});
    EXPECT_TRUE(archive.is_unique(shape, shifted, 1e-4, match));
    EXPECT_FALSE(archive.is_unique(shape, shifted, 0.2, match)) << "differences of 0.01..0.03";
  }
  // With two archived programs, matching every record of one of them is enough.
  const Program a = one_line(kAddOp, {kObservation, 1}, {kObservation, 1});
  const Program b = one_line(kMinus, {kObservation, 5}, {kObservation, 1});
  const Archive two = archive_of({a, b}, 3);
  EXPECT_FALSE(two.is_unique(shape, b));
  EXPECT_TRUE(two.is_unique(shape, one_line(kMinus, {kObservation, 5}, {kObservation, 2})));
}

// Non-finite bids: ours treats NaN = NaN and -inf = -inf as the same behaviour; GEGELATI's
// |a - b| <= tolerance is false for them, so such a program always passes as unique.
TEST(Archive, NonFiniteBidsInBothComparisons) {
  const Agent shape = testing::study_shape();
  const Program nan_bid = one_line(kDiv, {kRegisters, 1}, {kRegisters, 2});   // 0 / 0
  const Program minus_inf = one_line(kLn, {kRegisters, 1}, {kRegisters, 1});  // ln(0)
  const Archive archive = archive_of({nan_bid, minus_inf}, 2);
  ASSERT_TRUE(std::isnan(archive.records()[0].bid));
  ASSERT_EQ(archive.records()[2].bid, -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(archive.is_unique(shape, nan_bid, 1e-4, BidMatch::kNonFiniteAlike));
  EXPECT_FALSE(archive.is_unique(shape, minus_inf, 1e-4, BidMatch::kNonFiniteAlike));
  EXPECT_TRUE(archive.is_unique(shape, nan_bid, 1e-4, BidMatch::kGegelati));
  EXPECT_TRUE(archive.is_unique(shape, minus_inf, 1e-4, BidMatch::kGegelati));
}

// remove_teams drops the teams and every program no edge uses, renumbers what is left in order
// and keeps records, uids and the action vertices' records aligned.
TEST(PopulationRemoval, RemoveTeamsKeepsEverythingElseAligned) {
  Population pop;
  pop.graph.actions = {{0, "a"}, {1, "b"}};
  pop.action_records = {{100, 1.0, 1}, {101, 2.0, 1}};
  for (int p = 0; p < 4; ++p)
    pop.add_program(one_line(kAddOp, {kObservation, static_cast<std::uint16_t>(p)}));
  // team 0 -> team 2 (programs 0, 3), team 1 -> actions (program 1 twice, shared with team 2),
  // team 2 -> actions (programs 1, 2).
  pop.add_team({{{0, {VertexRef::kTeam, 2}}, {3, {VertexRef::kAction, 0}}}});
  pop.add_team({{{1, {VertexRef::kAction, 1}}, {1, {VertexRef::kAction, 0}}}});
  pop.add_team({{{1, {VertexRef::kAction, 0}}, {2, {VertexRef::kAction, 1}}}});
  pop.teams[2].score_sum = 7;
  pop.teams[2].evaluations = 1;
  const std::uint64_t uid2 = pop.teams[2].uid, program2_uid = pop.program_uids[2];
  pop.remove_teams({0, 1});
  ASSERT_EQ(pop.graph.teams.size(), 1u);
  EXPECT_EQ(pop.teams[0].uid, uid2);
  EXPECT_EQ(pop.teams[0].score(), 7);
  ASSERT_EQ(pop.graph.programs.size(), 2u);  // programs 1 and 2
  EXPECT_EQ(pop.program_uids[1], program2_uid);
  EXPECT_EQ(pop.graph.teams[0].edges[0].program, 0u);
  EXPECT_EQ(pop.graph.teams[0].edges[1].program, 1u);
  EXPECT_EQ(pop.action_records.size(), 2u);
  EXPECT_EQ(pop.root_teams(), std::vector<std::uint32_t>{0});
}

// Root teams with given scores (all evaluated), to actions only; action 1 is a root.
Population scored_roots(const std::vector<double>& scores) {
  Population pop;
  pop.graph.actions = {{0, "a"}, {1, "b"}};
  pop.action_records = {{900, 0.0, 0}, {901, 0.0, 0}};
  pop.add_program(one_line(kAddOp, {kObservation, 1}));
  for (double s : scores) {
    const std::uint32_t t =
        pop.add_team({{{0, {VertexRef::kAction, 0}}, {0, {VertexRef::kAction, 0}}}});
    pop.teams[t].score_sum = s;
    pop.teams[t].evaluations = 1;
  }
  return pop;
}

TEST(Selection, RemovalInBothRuleSets) {
  for (const EvolutionMode mode : {EvolutionMode::kTpgExplain, EvolutionMode::kGegelati14}) {
    TrainParams p = testing::params_in(mode);
    p.tpg.nbRoots = 8;  // floor(0.5 * 8) = 4 removed
    const Population pop = scored_roots({3, 1, 2, 1, 5, 2});
    // Ties in root order: the earlier of equal scores goes first.
    EXPECT_EQ(teams_to_remove(pop, p), (std::vector<std::uint32_t>{1, 3, 2, 5}));
    // Fewer root teams than the count: ours keeps one, GEGELATI's takes them all.
    const Population few = scored_roots({4, 2, 3});
    EXPECT_EQ(teams_to_remove(few, p).size(), mode == EvolutionMode::kGegelati14 ? 3u : 2u);
  }
}

// Spared roots are never removed and not replaced: the count taken stays the same while others
// are left, and the removal keeps its order among the rest.
TEST(Selection, RemovalSparesNicheElites) {
  TrainParams p = testing::params_in(EvolutionMode::kTpgExplain);
  p.tpg.nbRoots = 8;
  const Population pop = scored_roots({3, 1, 2, 1, 5, 2});
  EXPECT_EQ(teams_to_remove(pop, p, {1, 2}), (std::vector<std::uint32_t>{3, 5, 0, 4}));
  EXPECT_EQ(teams_to_remove(pop, p, {0, 1, 2, 3}), (std::vector<std::uint32_t>{5, 4}));
  EXPECT_EQ(teams_to_remove(pop, p, {0, 1, 2, 3, 4}), (std::vector<std::uint32_t>{5}));
}

// fitnessSharing: a ranking replaces the scores (ties in root order as before).
TEST(Selection, RemovalByARanking) {
  TrainParams p = testing::params_in(EvolutionMode::kTpgExplain);
  p.tpg.nbRoots = 8;
  const Population pop = scored_roots({3, 1, 2, 1, 5, 2});
  const std::vector<double> ranking{0.1, 0.9, 0.4, 0.2, 0.1, 0.8};
  EXPECT_EQ(teams_to_remove(pop, p, {}, &ranking), (std::vector<std::uint32_t>{0, 4, 3, 2}));
  EXPECT_EQ(teams_to_remove(pop, p, {0}, &ranking), (std::vector<std::uint32_t>{4, 3, 2, 5}));
}

// Shares of three forests: outcomes are scaled by each forest's lowest and highest score, then
// divided by the forest's sum, so a forest few fly well is worth more to each of them.
TEST(Selection, ForestShares) {
  // Forest 0: -25, 100, 100 (outcomes 0, 1, 1); forest 1: 10, 10 (all equal: nothing to share);
  // forest 2: 0, 50, 100 (0, 0.5, 1: shares 0, 1/3, 2/3); forest 3: one winner of four.
  const std::vector<int> forest{0, 0, 0, 1, 1, 2, 2, 2, 3, 3, 3, 3};
  const std::vector<double> score{-25, 100, 100, 10, 10, 0, 50, 100, -25, -25, -25, 100};
  const std::vector<double> share = forest_shares(forest, score, 4);
  const std::vector<double> expected{0, 0.5, 0.5, 0, 0, 0, 1.0 / 3, 2.0 / 3, 0, 0, 0, 1};
  ASSERT_EQ(share.size(), expected.size());
  for (std::size_t j = 0; j < share.size(); ++j) EXPECT_NEAR(share[j], expected[j], 1e-12) << j;
  // Cubed (fitnessSharingExponent 3): each share to the third power, forest by forest.
  const std::vector<double> cubed = forest_shares(forest, score, 4, 3.0);
  const std::vector<double> expected_cubed{0, 0.125, 0.125, 0, 0, 0, 1.0 / 27, 8.0 / 27, 0, 0, 0, 1};
  ASSERT_EQ(cubed.size(), expected_cubed.size());
  for (std::size_t j = 0; j < cubed.size(); ++j)
    EXPECT_NEAR(cubed[j], expected_cubed[j], 1e-12) << j;
  // A forest without an episode is no problem, and none at all gives none.
  EXPECT_EQ(forest_shares({1}, {5}, 3), std::vector<double>{0.0});
  EXPECT_TRUE(forest_shares({}, {}, 2).empty());
}

// A root's niche is its second most used action (ties to the lower id; -1 for a root that used a
// single action); the elite of a niche is its best score, the first root of equal ones; roots
// with no counts (not evaluated this generation) have no niche.
TEST(Selection, NicheElitesByActionProfile) {
  const Population pop = scored_roots({3, 1, 2, 1, 5, 2, 9});
  const std::vector<std::uint32_t> roots = {0, 1, 2, 3, 4, 5, 6};
  const std::vector<std::vector<std::uint32_t>> counts = {
      {5, 3, 0, 0},  // niche 1, score 3
      {1, 3, 3, 0},  // niche 2: of equal counts the lower action id is the most used
      {4, 4, 0, 0},  // niche 1 again (equal counts), score 2: root 0 stays its elite
      {0, 0, 0, 7},  // niche -1: one action only
      {3, 5, 0, 0},  // niche 0 (the second most used), score 5
      {0, 2, 2, 1},  // niche 2, score 2: beats root 1
      {0, 0, 0, 0},  // not evaluated: no niche, whatever its score
  };
  EXPECT_EQ(niche_elites(pop, roots, counts), (std::vector<std::uint32_t>{0, 3, 4, 5}));
  const Population tied = scored_roots({2, 2});
  EXPECT_EQ(niche_elites(tied, {0, 1}, {{1, 0}, {1, 0}}), (std::vector<std::uint32_t>{0}));
}

TEST(Selection, BestRootInBothRuleSets) {
  Population pop = scored_roots({3, 5, 1, 5, 2});
  // Equal best scores: ours takes the first, GEGELATI the last (its result map's last element).
  EXPECT_EQ(best_root_candidate(pop, EvolutionMode::kTpgExplain), (VertexRef{VertexRef::kTeam, 1}));
  EXPECT_EQ(best_root_candidate(pop, EvolutionMode::kGegelati14), (VertexRef{VertexRef::kTeam, 3}));
  // GEGELATI evaluates an action without incoming edge as a policy, and it can be the best.
  pop.action_records[1] = {901, 9.0, 1};
  EXPECT_EQ(best_root_candidate(pop, EvolutionMode::kGegelati14),
            (VertexRef{VertexRef::kAction, 1}));
  EXPECT_EQ(best_root_candidate(pop, EvolutionMode::kTpgExplain), (VertexRef{VertexRef::kTeam, 1}));
  // The kept root stays unless strictly beaten or gone.
  const VertexRef kept{VertexRef::kTeam, 1};
  EXPECT_FALSE(replaces_kept_root(pop, kept, {VertexRef::kTeam, 3}));
  EXPECT_TRUE(replaces_kept_root(pop, kept, {VertexRef::kAction, 1}));
  EXPECT_TRUE(replaces_kept_root(pop, std::nullopt, {VertexRef::kTeam, 0}));
  EXPECT_FALSE(best_root_candidate(scored_roots({}), EvolutionMode::kTpgExplain).has_value());
}

TEST(EpisodeRecording, GeometricGaps) {
  Rng rng(41);
  const double p = 0.3;
  std::vector<long> gaps(11, 0);  // 1..10, and more than 10
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t g = geometric_gap(p, rng);
    ASSERT_GE(g, 1u);
    ++gaps[std::min<std::uint64_t>(g, 11) - 1];
  }
  std::vector<double> exact(11);
  for (int k = 1; k <= 10; ++k) exact[static_cast<std::size_t>(k) - 1] = std::pow(1 - p, k - 1) * p;
  exact[10] = std::pow(1 - p, 10);
  expect_frequencies(gaps, exact, "gaps");
  EXPECT_EQ(geometric_gap(1.0, rng), 1u);
  EXPECT_EQ(geometric_gap(0.0, rng), UINT64_MAX);
}

// A synthetic task: 40 steps of a fixed observation.
class FixedTask : public LearningEnvironment {
 public:
  int nb_actions() const override { return 2; }
  int observation_size() const override { return 72; }
  std::string action_label(int a) const override { return std::to_string(a); }
  void reset(std::uint64_t) override { steps_ = 0; }
  const double* observation() const override { return obs_.data(); }
  bool step(int) override { return ++steps_ >= 40; }
  double score() const override { return steps_; }

 private:
  std::vector<double> obs_ = std::vector<double>(72, 0.5);
  int steps_ = 0;
};

// One team of 3 edges, two of which share a program: GEGELATI records once per edge evaluation
// (3 per decision), our reservoir once per program run (2 per sampled decision).
Agent shared_program_agent() {
  Agent agent = testing::study_shape();
  agent.actions = {{0, "a"}, {1, "b"}};
  agent.programs = {one_line(kAddOp, {kObservation, 1}), one_line(kMinus, {kObservation, 2})};
  agent.teams = {
      {{{0, {VertexRef::kAction, 0}}, {1, {VertexRef::kAction, 1}}, {0, {VertexRef::kAction, 1}}}}};
  agent.roots = compute_roots(agent);
  return agent;
}

TEST(EpisodeRecording, RecordedEpisodeTakesEachEdgeEvaluationWithTheProbability) {
  const CompiledAgent compiled = compile_agent(shared_program_agent());
  DecisionState state(compiled);
  FixedTask task;
  const VertexRef root{VertexRef::kTeam, 0};
  Rng rng(42);
  EpisodeResult all;
  run_recorded_episode(compiled, state, task, root, 1, 1000, 1.0, rng, all);
  EXPECT_EQ(all.steps, 40u);
  EXPECT_EQ(all.record_count(), 120u);  // every edge of every decision
  EXPECT_EQ(all.bids[0].size(), 3u);
  long recorded = 0;
  const int episodes = 2000;
  for (int i = 0; i < episodes; ++i) {
    EpisodeResult some;
    run_recorded_episode(compiled, state, task, root, 1, 1000, 0.05, rng, some);
    recorded += static_cast<long>(some.record_count());
  }
  const double n = 120.0 * episodes;
  EXPECT_NEAR(recorded / n, 0.05, testing::kSigmas * testing::binomial_sd(0.05, n));
  EpisodeResult sampled;
  run_sampled_episode(compiled, state, task, root, 1, 1000, 5, rng, sampled);
  EXPECT_EQ(sampled.observations.size(), 5u);
  EXPECT_EQ(sampled.bids[0].size(), 2u);  // each program once per decision
  EXPECT_EQ(sampled.score, 40);
}

}  // namespace
}  // namespace tpgx::tpg
