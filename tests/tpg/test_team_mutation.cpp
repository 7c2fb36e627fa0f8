// Team operators, populate and the initial graph in both rule sets (population.hpp,
// gegelati_population.hpp): distributions against exact probabilities computed here, invariants
// (at least 2 edges after deletion, at most maxOutgoingEdges, no cycle) and edge cases.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/tpg/evolution/gegelati_population.hpp"
#include "core/tpg/evolution/population.hpp"
#include "core/tpg/evolution/random_index.hpp"
#include "core/util/json_config.hpp"
#include "tests/tpg/evolution_testing.hpp"

namespace tpgx::tpg {
namespace {

using testing::capped_run_lengths;
using testing::expect_distinguishable;
using testing::expect_frequencies;

constexpr int kTeamDraws = 100000;
const EvolutionMode kModes[] = {EvolutionMode::kTpgExplain, EvolutionMode::kGegelati14};

bool is_gegelati(EvolutionMode mode) { return mode == EvolutionMode::kGegelati14; }

// Teams with the given edge counts; edge k (counted over all teams) goes to action k mod
// nb_actions with its own one-line program.
Population make_population(int nb_actions, const std::vector<int>& edges_per_team) {
  Population pop;
  pop.graph.nb_registers = 16;
  pop.graph.nb_constants = 5;
  pop.graph.observation_size = 72;
  for (int a = 0; a < nb_actions; ++a) pop.graph.actions.push_back({a, std::to_string(a)});
  std::uint32_t next = 0;
  for (int count : edges_per_team) {
    Team team;
    for (int e = 0; e < count; ++e) {
      Line line;
      line.instruction = 1;
      line.operands[1] = {kObservation, static_cast<std::uint16_t>(next)};
      const std::uint32_t prog = pop.add_program({{line}, {1, 2, 3, 4, 5}});
      team.edges.push_back(
          {prog, {VertexRef::kAction, next++ % static_cast<std::uint32_t>(nb_actions)}});
    }
    pop.add_team(std::move(team));
  }
  return pop;
}

std::vector<std::uint32_t> all_teams(const Population& pop) {
  std::vector<std::uint32_t> teams(pop.graph.teams.size());
  for (std::uint32_t i = 0; i < teams.size(); ++i) teams[i] = i;
  return teams;
}

// A fresh copy of team `parent` mutated with the rules of `mode`; returns the copy's index.
std::uint32_t mutated_copy(Population& pop, std::uint32_t parent, const TrainParams& params,
                           Rng& rng) {
  static const Archive empty_archive(0);
  const std::vector<std::uint32_t> preexisting = all_teams(pop);
  const GegelatiPool pool = gegelati_pool(pop);
  const std::uint32_t child = pop.add_team(pop.graph.teams[parent]);
  if (is_gegelati(params.evolution)) {
    std::vector<std::uint32_t> new_programs;
    gegelati_mutate_team(pop, child, pool, params, new_programs, rng);
  } else {
    mutate_team(pop, child, preexisting, params, empty_archive, rng);
  }
  return child;
}

TrainParams team_params(EvolutionMode mode) {
  TrainParams p = testing::params_in(mode);
  p.tpg.pEdgeDeletion = 0.7;
  p.tpg.pEdgeAddition = 0.7;
  p.tpg.pProgramMutation = 0.2;
  p.tpg.pEdgeDestinationChange = 0;
  return p;
}

// How many edges a mutated copy of team 0 lost (sign -1) or gained (+1), over kTeamDraws copies,
// against the exact run-length probabilities of 1..cap changes under both rules: GEGELATI's
// running product (p, p^2, p^3 ...) and a constant p.
void check_edge_count_changes(const Population& base, TrainParams p, int cap, int sign,
                              std::uint64_t seed) {
  const std::size_t start = base.graph.teams[0].edges.size();
  Rng rng(seed);
  std::vector<long> changes(static_cast<std::size_t>(cap), 0);
  for (int i = 0; i < kTeamDraws; ++i) {
    Population pop = base;
    const std::uint32_t child = mutated_copy(pop, 0, p, rng);
    const std::size_t size = pop.graph.teams[child].edges.size();
    ASSERT_GE(size, 2u);
    ASSERT_LE(size, std::max(start, static_cast<std::size_t>(p.tpg.maxOutgoingEdges)));
    const long change = sign * (static_cast<long>(size) - static_cast<long>(start));
    ASSERT_GE(change, 1);
    ++changes[static_cast<std::size_t>(change - 1)];
  }
  const double rate = sign < 0 ? p.tpg.pEdgeDeletion : p.tpg.pEdgeAddition;
  std::vector<double> mine = capped_run_lengths(rate, cap, is_gegelati(p.evolution));
  std::vector<double> other = capped_run_lengths(rate, cap, !is_gegelati(p.evolution));
  mine.erase(mine.begin());
  other.erase(other.begin());
  expect_frequencies(changes, mine, testing::mode_name(p.evolution));
  expect_distinguishable(mine, other, kTeamDraws, testing::mode_name(p.evolution));
}

// Deletions per child: the first is certain above 2 edges; GEGELATI continues with p, p^2, p^3
// (running product), ours with p each time. A 10-edge parent can lose 1..8 edges.
TEST(TeamOperators, EdgeDeletionsPerChild) {
  for (const EvolutionMode mode : kModes) {
    TrainParams p = team_params(mode);
    p.tpg.maxOutgoingEdges = 2;  // no additions
    check_edge_count_changes(make_population(12, {10, 2}), p, 8, -1, 21);
  }
}

// Additions per child below maxOutgoingEdges (8, from a 2-edge parent: 1..6). Without the limit
// the expected extras beyond the first are p / (1 - p) = 2.33 with a constant p = 0.7 and
// p + p^3 + p^6 + ... = 1.19 with GEGELATI's running product.
TEST(TeamOperators, EdgeAdditionsPerChild) {
  double product_extras = 0, term = 1;
  for (int k = 1; k < 60; ++k) product_extras += (term *= std::pow(0.7, k));
  EXPECT_NEAR(product_extras, 1.194, 1e-3);
  for (const EvolutionMode mode : kModes) {
    TrainParams p = team_params(mode);
    p.tpg.maxOutgoingEdges = 8;
    check_edge_count_changes(make_population(12, {2, 3, 3}), p, 6, +1, 22);
  }
}

// Which edge an addition copies: GEGELATI draws uniformly among all edges that existed before the
// generation; ours draws a team, then one of its edges. Teams of 2, 1 and 3 edges to distinct
// actions; one addition (maxOutgoingEdges 3), no destination change: the copy's action tells.
TEST(TeamOperators, AddedEdgeOrigin) {
  const std::vector<double> uniform_edges(6, 1 / 6.0);
  const std::vector<double> team_then_edge{1 / 6.0, 1 / 6.0, 1 / 3.0, 1 / 9.0, 1 / 9.0, 1 / 9.0};
  for (const EvolutionMode mode : kModes) {
    TrainParams p = team_params(mode);
    p.tpg.maxOutgoingEdges = 3;
    const Population base = make_population(6, {2, 1, 3});
    Rng rng(23);
    std::vector<long> origin(6, 0);
    for (int i = 0; i < kTeamDraws; ++i) {
      Population pop = base;
      const std::uint32_t child = mutated_copy(pop, 0, p, rng);
      ASSERT_EQ(pop.graph.teams[child].edges.size(), 3u);
      ++origin[pop.graph.teams[child].edges[2].destination.index];
    }
    const auto& mine = is_gegelati(mode) ? uniform_edges : team_then_edge;
    const auto& other = is_gegelati(mode) ? team_then_edge : uniform_edges;
    expect_frequencies(origin, mine, testing::mode_name(mode));
    expect_distinguishable(mine, other, kTeamDraws, testing::mode_name(mode));
  }
}

// GEGELATI never copies an edge leaving or entering the mutated team; with no edge to copy the
// team gets none (GEGELATI itself would fail there). Ours with no other team adds nothing.
TEST(TeamOperators, AdditionEdgeCases) {
  TrainParams p = team_params(EvolutionMode::kGegelati14);
  Population pop = make_population(8, {2, 1, 3});
  pop.graph.teams[1].edges[0].destination = {VertexRef::kTeam, 2};  // enters team 2
  p.tpg.maxOutgoingEdges = 4;
  Rng rng(24);
  for (int i = 0; i < 2000; ++i) {
    Population copy = pop;
    const GegelatiPool pool = gegelati_pool(copy);
    std::vector<std::uint32_t> new_programs;
    copy.graph.teams[2].edges.resize(2);  // room for additions, no deletion
    gegelati_mutate_team(copy, 2, pool, p, new_programs, rng);
    for (std::size_t e = 2; e < copy.graph.teams[2].edges.size(); ++e)
      EXPECT_LT(copy.graph.teams[2].edges[e].destination.index, 2u) << "only team 0's edges";
  }
  for (const EvolutionMode mode : kModes) {
    TrainParams q = team_params(mode);
    q.tpg.maxOutgoingEdges = 5;
    Population alone = make_population(4, {2});
    const Archive empty_archive(0);
    std::vector<std::uint32_t> new_programs;
    if (is_gegelati(mode))
      gegelati_mutate_team(alone, 0, GegelatiPool{}, q, new_programs, rng);
    else
      mutate_team(alone, 0, {0}, q, empty_archive, rng);
    EXPECT_EQ(alone.graph.teams[0].edges.size(), 2u) << testing::mode_name(mode);
  }
}

// Both rule sets (the same rule): each edge's program is mutated with pProgramMutation, passes
// repeated until at least one was; with 2 edges P(1) = 2q(1-q) / (1-(1-q)^2), P(2) = q^2 / ...
TEST(TeamOperators, ProgramMutationsPerChild) {
  const double q = 0.2, none = (1 - q) * (1 - q);
  for (const EvolutionMode mode : kModes) {
    TrainParams p = team_params(mode);
    p.tpg.maxOutgoingEdges = 2;
    const Population base = make_population(4, {2, 2});
    Rng rng(25);
    std::vector<long> mutated(2, 0);
    for (int i = 0; i < kTeamDraws / 2; ++i) {
      Population pop = base;
      const std::size_t programs_before = pop.graph.programs.size();
      const std::uint32_t child = mutated_copy(pop, 0, p, rng);
      int count = 0;
      for (const Edge& e : pop.graph.teams[child].edges) count += e.program >= programs_before;
      ASSERT_GE(count, 1);
      ++mutated[static_cast<std::size_t>(count - 1)];
    }
    expect_frequencies(mutated, {2 * q * (1 - q) / (1 - none), q * q / (1 - none)},
                       testing::mode_name(mode));
  }
}

// Both rule sets (the same rule): a mutated edge changes destination with
// pEdgeDestinationChange, to a uniform action with pEdgeDestinationIsAction, else to a uniform
// team of those before the generation (never the copy itself: no cycle).
TEST(TeamOperators, DestinationChanges) {
  for (const EvolutionMode mode : kModes) {
    TrainParams p = team_params(mode);
    p.tpg.maxOutgoingEdges = 2;
    p.tpg.pProgramMutation = 1;
    p.tpg.pEdgeDestinationChange = 1;
    p.tpg.pEdgeDestinationIsAction = 0.5;
    const Population base = make_population(4, {2, 2, 2});
    Rng rng(26);
    std::vector<long> where(7, 0);  // actions 0..3, teams 0..2
    for (int i = 0; i < kTeamDraws / 2; ++i) {
      Population pop = base;
      const std::uint32_t child = mutated_copy(pop, 0, p, rng);
      for (const Edge& e : pop.graph.teams[child].edges) {
        ASSERT_TRUE(!e.destination.is_team() || e.destination.index < 3);
        ++where[e.destination.is_team() ? 4 + e.destination.index : e.destination.index];
      }
    }
    expect_frequencies(where, {0.125, 0.125, 0.125, 0.125, 1 / 6.0, 1 / 6.0, 1 / 6.0},
                       testing::mode_name(mode));
  }
}

// A parent is the best of parentTournamentSize uniform draws: with n roots of distinct scores,
// the r-th lowest wins with probability (r/n)^k - ((r-1)/n)^k. Size 1 is the uniform draw every
// run made before the key existed: the same index from the same stream.
TEST(Populate, TournamentParents) {
  Population pop = make_population(4, {2, 2, 2, 2, 2});
  const double scores[] = {3.0, -1.0, 7.0, 0.5, 2.0};  // ranks (1 = lowest): 4, 1, 5, 2, 3
  const int rank[] = {4, 1, 5, 2, 3};
  for (std::size_t t = 0; t < 5; ++t) pop.teams[t] = {pop.teams[t].uid, scores[t], 1};
  const std::vector<std::uint32_t> parents = all_teams(pop);
  for (const int k : {1, 3}) {
    Rng rng(91), uniform(91);
    std::vector<long> counts(5, 0);
    for (int i = 0; i < kTeamDraws; ++i) {
      const std::uint32_t parent = draw_parent(pop, parents, k, rng);
      if (k == 1) {
        ASSERT_EQ(parent, parents[uniform_below<std::uint32_t>(uniform, 5)]);
      }
      ++counts[parent];
    }
    std::vector<double> probs(5);
    for (std::size_t t = 0; t < 5; ++t)
      probs[t] = std::pow(rank[t] / 5.0, k) - std::pow((rank[t] - 1) / 5.0, k);
    expect_frequencies(counts, probs, "tournament of " + std::to_string(k));
  }
  // Unevaluated roots tie: the first draw stands, so every root stays equally likely.
  for (auto& record : pop.teams) record = {record.uid, 0.0, 0};
  Rng rng(5);
  std::vector<long> counts(5, 0);
  for (int i = 0; i < kTeamDraws; ++i) ++counts[draw_parent(pop, parents, 4, rng)];
  expect_frequencies(counts, std::vector<double>(5, 0.2), "tournament of unevaluated roots");
}

// populate's target: ours counts root teams; GEGELATI counts actions without incoming edge too.
TEST(Populate, RootCountInBothRuleSets) {
  for (const EvolutionMode mode : kModes) {
    TrainParams p = team_params(mode);
    p.tpg.nbRoots = 12;
    p.tpg.maxOutgoingEdges = 5;
    Population pop = make_population(4, {2, 2});
    pop.graph.teams[1].edges[0].destination.index = 0;  // actions 0 and 1 used, 2 and 3 roots
    pop.graph.teams[1].edges[1].destination.index = 1;
    ASSERT_EQ(pop.root_actions().size(), 2u);
    const Archive empty_archive(0);
    Rng rng(27);
    populate(pop, p, empty_archive, rng);
    if (is_gegelati(mode)) {
      EXPECT_EQ(gegelati_root_count(pop), 12u);
      EXPECT_EQ(pop.root_teams().size(), 10u);
    } else {
      EXPECT_EQ(pop.root_teams().size(), 12u);
    }
  }
}

// Many generations of populate and removal keep the graph valid (no cycle), every team within
// 2..maxOutgoingEdges edges, in both rule sets.
TEST(Populate, InvariantsOverGenerations) {
  for (const EvolutionMode mode : kModes) {
    TrainParams p = testing::params_in(mode);
    p.tpg.nbRoots = 30;
    p.prog.maxProgramSize = 12;
    p.tpg.pEdgeDestinationChange = 0.3;
    std::vector<std::string> labels;
    for (int a = 0; a < 6; ++a) labels.push_back(std::to_string(a));
    Rng rng(28);
    Population pop = initial_population(p, labels, 72, rng);
    const Archive empty_archive(0);
    for (int g = 0; g < 30; ++g) {
      populate(pop, p, empty_archive, rng);
      Agent check = pop.graph;
      check.roots = compute_roots(check);
      ASSERT_NO_THROW(validate_agent(check)) << testing::mode_name(mode) << " generation " << g;
      for (const Team& t : pop.graph.teams) {
        ASSERT_GE(t.edges.size(), 2u);
        ASSERT_LE(t.edges.size(), static_cast<std::size_t>(p.tpg.maxOutgoingEdges));
      }
      std::vector<std::uint32_t> roots = pop.root_teams(), removed;
      for (std::uint32_t r : roots)
        if (rng.chance(0.5)) removed.push_back(r);
      if (removed.size() == roots.size()) removed.pop_back();
      pop.remove_teams(removed);
    }
  }
}

// GEGELATI re-creates the graph when no root team is left; ours leaves the population as it is.
TEST(Populate, NoRootTeamLeft) {
  std::vector<std::string> labels{"a", "b", "c", "d"};
  for (const EvolutionMode mode : kModes) {
    TrainParams p = testing::params_in(mode);
    p.tpg.nbRoots = 10;
    Rng rng(29);
    Population pop = initial_population(p, labels, 72, rng);
    pop.remove_teams(all_teams(pop));
    ASSERT_TRUE(pop.graph.teams.empty());
    const std::uint64_t next_uid = pop.next_uid;
    populate(pop, p, Archive(0), rng);
    if (is_gegelati(mode)) {
      EXPECT_EQ(gegelati_root_count(pop), 10u);
      for (const TeamRecord& rec : pop.teams) EXPECT_GE(rec.uid, next_uid);
    } else {
      EXPECT_TRUE(pop.graph.teams.empty());
    }
  }
}

// Every program a GEGELATI populate creates is unique against the archive (GEGELATI's test).
TEST(Populate, NewProgramsAreUniqueAgainstTheArchive) {
  TrainParams p = testing::params_in(EvolutionMode::kGegelati14);
  p.tpg.nbRoots = 40;
  p.prog.maxProgramSize = 4;
  std::vector<std::string> labels{"a", "b", "c", "d"};
  Rng rng(30);
  Population pop = initial_population(p, labels, 72, rng);
  // Archive every initial program's bids on a few observations.
  Archive archive(100000);
  std::vector<std::vector<double>> observations;
  for (int o = 0; o < 5; ++o) {
    std::vector<double> obs(72);
    for (double& v : obs) v = rng.uniform(0, 1);
    observations.push_back(obs);
  }
  std::vector<ArchiveRecord> records;
  for (std::size_t prog = 0; prog < pop.graph.programs.size(); ++prog) {
    const std::vector<double> bids =
        program_bids(pop.graph, pop.graph.programs[prog], observations);
    for (std::uint32_t o = 0; o < 5; ++o) records.push_back({o, pop.program_uids[prog], bids[o]});
  }
  archive.add(observations, records);
  const std::size_t before = pop.graph.programs.size();
  EXPECT_EQ(populate(pop, p, archive, rng), 0);
  ASSERT_GT(pop.graph.programs.size(), before);
  for (std::size_t prog = before; prog < pop.graph.programs.size(); ++prog)
    EXPECT_TRUE(archive.is_unique(pop.graph, pop.graph.programs[prog], 1e-4, BidMatch::kGegelati));
}

// initRandomTPG: 2 x initial_roots programs; team t < nbActions to actions t and t+1; 2 to
// maxInitOutgoingEdges edges; programs shared. Ours: one program per edge, distinct actions.
TEST(InitialGraph, StructureInBothRuleSets) {
  std::vector<std::string> labels{"a", "b", "c", "d"};
  for (const EvolutionMode mode : kModes) {
    TrainParams p = testing::params_in(mode);
    p.tpg.nbRoots = 12;  // initial_roots = max(6, 4) = 6
    Rng rng(31);
    const Population pop = initial_population(p, labels, 72, rng);
    ASSERT_EQ(pop.graph.teams.size(), 6u);
    std::size_t edges = 0;
    std::set<std::uint32_t> reached;
    for (std::size_t t = 0; t < pop.graph.teams.size(); ++t) {
      const auto& team = pop.graph.teams[t].edges;
      edges += team.size();
      EXPECT_GE(team.size(), 2u);
      EXPECT_LE(team.size(), 3u);
      for (const Edge& e : team) reached.insert(e.destination.index);
      if (is_gegelati(mode) && t < 4) {
        EXPECT_EQ(team[0].destination.index, t);
        EXPECT_EQ(team[1].destination.index, (t + 1) % 4);
        EXPECT_EQ(team[0].program, 2 * t);
      }
    }
    EXPECT_EQ(reached.size(), 4u) << "every action has an incoming edge";
    EXPECT_EQ(pop.graph.programs.size(), is_gegelati(mode) ? 12u : edges);
    EXPECT_EQ(pop.action_records.size(), is_gegelati(mode) ? 4u : 0u);
  }
  TrainParams bad = testing::params_in(EvolutionMode::kGegelati14);
  bad.tpg.maxInitOutgoingEdges = 5;
  Rng rng(32);
  EXPECT_THROW(initial_population(bad, labels, 72, rng), ConfigError);
}

// An extra initial edge takes the less used of two random programs the team lacks: with 3
// actions and 3 teams (programs 0..5, team t on 2t and 2t+1), team 1 never takes the program
// team 0's extra edge already uses twice; it takes the three others with 1/3 each.
TEST(InitialGraph, ExtraEdgesTakeTheLessUsedProgram) {
  std::vector<std::string> labels{"a", "b", "c"};
  TrainParams p = testing::params_in(EvolutionMode::kGegelati14);
  p.tpg.nbRoots = 6;  // initial_roots = max(3, 3) = 3
  p.prog.maxProgramSize = 2;
  std::vector<long> taken(4, 0);  // team 1's extra: 0, 1, the other of {4, 5}, team 0's extra
  for (std::uint64_t seed = 0; seed < 20000; ++seed) {
    Rng rng(seed);
    const Population pop = initial_population(p, labels, 72, rng);
    const auto& team0 = pop.graph.teams[0].edges;
    const auto& team1 = pop.graph.teams[1].edges;
    if (team0.size() < 3 || team1.size() < 3 || team0[2].program < 4) continue;
    const std::uint32_t k = team0[2].program, chosen = team1[2].program;
    ++taken[chosen == k ? 3 : chosen <= 1 ? chosen : 2];
  }
  expect_frequencies(taken, {1 / 3.0, 1 / 3.0, 1 / 3.0, 0.0}, "team 1's extra program");
}

// mirrored_program maps observation operands (their location modulo the observation size)
// through the mirror, and leaves registers and constants.
TEST(MirrorEdges, MirroredProgramReadsTheMirroredInputs) {
  EdgeMirror m;
  for (std::uint32_t i = 0; i < 4; ++i) m.input.push_back(3 - i);
  Program p;
  p.constants = {1, 2};
  p.lines = {{1, 0, {{kObservation, 1}, {kRegisters, 3}}},
             {2, 1, {{kConstants, 1}, {kObservation, 6}}}};
  const Program q = mirrored_program(p, m);
  EXPECT_EQ(q.lines[0].operands[0], (Operand{kObservation, 2}));
  EXPECT_EQ(q.lines[0].operands[1], (Operand{kRegisters, 3}));
  EXPECT_EQ(q.lines[1].operands[0], (Operand{kConstants, 1}));
  EXPECT_EQ(q.lines[1].operands[1], (Operand{kObservation, 1}));  // 6 mod 4 = 2, mirrored to 1
  EXPECT_EQ(q.constants, p.constants);
  EXPECT_EQ(mirrored_program(q, m).lines[0], p.lines[0]);
}

// With pMirrorEdge 1 every added edge is the mirror of an edge the child had before it (its
// program mirrored, its action mirrored), unless a program mutation changed it afterwards; with
// 0 none is, and the draws are those of the default rules.
TEST(MirrorEdges, AddedEdgesMirrorTheChildsOwn) {
  EdgeMirror m;
  for (std::uint32_t i = 0; i < 72; ++i) m.input.push_back((108 - i) % 72);
  for (std::uint32_t a = 0; a < 8; ++a) m.action.push_back((8 - a) % 8);
  TrainParams params;
  params.tpg.pEdgeDestinationChange = 0;
  params.tpg.pProgramMutation = 0.01;  // about one edge a child: few mirrors changed afterwards
  static const Archive empty_archive(0);
  for (const double p : {0.0, 1.0}) {
    params.pMirrorEdge = p;
    Rng rng(5);
    int added = 0, mirrors = 0;
    for (int draw = 0; draw < 300; ++draw) {
      Population pop = make_population(8, {2, 3, 2, 4});
      const std::uint32_t child = pop.add_team(pop.graph.teams[0]);
      mutate_team(pop, child, all_teams(pop), params, empty_archive, rng, &m);
      const std::vector<Edge>& edges = pop.graph.teams[child].edges;
      // The parent's two edges come first (a team of two loses none); the rest were added.
      for (std::size_t e = 2; e < edges.size(); ++e) {
        ++added;
        for (std::size_t f = 0; f < e; ++f)
          if (pop.graph.programs[edges[e].program] ==
                  mirrored_program(pop.graph.programs[edges[f].program], m) &&
              edges[e].destination.index == m.action[edges[f].destination.index]) {
            ++mirrors;
            break;
          }
      }
    }
    ASSERT_GT(added, 300);
    if (p == 0) {
      EXPECT_EQ(mirrors, 0);
    } else {
      // A program mutation (at least one edge a child) can change a mirror afterwards.
      EXPECT_GT(mirrors, added / 2);
    }
  }
  // Without a mirror the key draws nothing: the child is the default rules' child.
  params.pMirrorEdge = 1.0;
  Rng a(9), b(9);
  Population with = make_population(8, {2, 3}), without = make_population(8, {2, 3});
  TrainParams plain = params;
  plain.pMirrorEdge = 0;
  mutate_team(with, with.add_team(with.graph.teams[0]), all_teams(with), params, empty_archive, a);
  mutate_team(without, without.add_team(without.graph.teams[0]), all_teams(without), plain,
              empty_archive, b);
  EXPECT_EQ(with.graph.teams, without.graph.teams);
}

}  // namespace
}  // namespace tpgx::tpg
