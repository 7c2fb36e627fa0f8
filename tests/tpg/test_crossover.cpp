// Crossover (crossover.hpp) and its two params keys in populate and mutate_team: the union and
// the uniform cut of two teams' edges, the head-and-tail splice of two programs against exact
// probabilities, and the children that populate and mutate_team make with each key at 0 and 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/tpg/evolution/crossover.hpp"
#include "core/tpg/evolution/population.hpp"
#include "tests/tpg/evolution_testing.hpp"

namespace tpgx::tpg {
namespace {

using testing::expect_frequencies;

constexpr int kCrossDraws = 60000;

Edge edge_to_action(std::uint32_t program, std::uint32_t action) {
  return {program, {VertexRef::kAction, action}};
}

// A program whose lines are told apart by their first operand's location (tag, tag + 1, ...).
Program tagged_program(int lines, std::uint16_t tag) {
  Program p;
  for (int l = 0; l < lines; ++l) {
    Line line;
    line.instruction = 1;
    line.operands[0] = {kObservation, static_cast<std::uint16_t>(tag + l)};
    p.lines.push_back(line);
  }
  p.constants = {static_cast<double>(tag), 0, 0, 0, 0};
  return p;
}

// Whether `out` is first's first k lines then second's lines from some j on, cut at max_lines.
bool is_splice(const Program& out, const Program& first, const Program& second,
               std::size_t max_lines) {
  for (std::size_t k = 0; k <= first.lines.size(); ++k)
    for (std::size_t j = 0; j <= second.lines.size(); ++j) {
      std::vector<Line> lines(first.lines.begin(), first.lines.begin() + static_cast<long>(k));
      lines.insert(lines.end(), second.lines.begin() + static_cast<long>(j), second.lines.end());
      if (lines.size() > max_lines) lines.resize(max_lines);
      if (lines.empty()) lines.push_back(first.lines.front());
      if (lines == out.lines) return true;
    }
  return false;
}

TEST(CrossTeams, UnionWithoutRepeatsDrawsNothingBelowTheCap) {
  Team child{{edge_to_action(0, 0), edge_to_action(1, 1)}};
  const Team other{{edge_to_action(1, 1), edge_to_action(2, 0), edge_to_action(1, 0)}};
  Rng rng(3), untouched(3);
  cross_teams(child, other, 10, rng);
  const std::vector<Edge> expected{edge_to_action(0, 0), edge_to_action(1, 1), edge_to_action(2, 0),
                                   edge_to_action(1, 0)};
  EXPECT_EQ(child.edges, expected);  // (1 -> 1) once; (1 -> 0) is another edge
  EXPECT_EQ(rng.below(1000), untouched.below(1000));
}

// Cutting six edges back to three by uniform removals keeps a uniform 3-subset: each edge, of
// either parent, survives with probability 1/2 (a sixth of the survivors each).
TEST(CrossTeams, TheCutTreatsBothParentsAlike) {
  const Team first{{edge_to_action(0, 0), edge_to_action(1, 0), edge_to_action(2, 0)}};
  const Team second{{edge_to_action(3, 0), edge_to_action(4, 0), edge_to_action(5, 0)}};
  Rng rng(11);
  std::vector<long> kept(6, 0);
  for (int i = 0; i < kCrossDraws; ++i) {
    Team child = first;
    cross_teams(child, second, 3, rng);
    ASSERT_EQ(child.edges.size(), 3u);
    std::set<std::uint32_t> programs;
    for (const Edge& e : child.edges) programs.insert(e.program);
    ASSERT_EQ(programs.size(), 3u);
    for (std::uint32_t p : programs) ++kept[p];
  }
  expect_frequencies(kept, std::vector<double>(6, 1.0 / 6), "surviving edges");
}

// The length of the splice of a 6-line and a 5-line program: k + (5 - j) for k uniform in 0..6
// and j uniform in 0..5, an empty splice counted as one line (first's first line).
TEST(CrossPrograms, HeadOfTheFirstThenTailOfTheSecond) {
  const Program first = tagged_program(6, 0), second = tagged_program(5, 20);
  std::vector<double> probs(12, 0.0);
  for (int k = 0; k <= 6; ++k)
    for (int j = 0; j <= 5; ++j)
      probs[static_cast<std::size_t>(std::max(1, k + 5 - j))] += 1.0 / 42;
  Rng rng(12);
  std::vector<long> lengths(12, 0);
  for (int i = 0; i < kCrossDraws; ++i) {
    const Program out = cross_programs(first, second, 96, rng);
    ASSERT_TRUE(is_splice(out, first, second, 96));
    ASSERT_EQ(out.constants, first.constants);
    ++lengths[out.lines.size()];
  }
  expect_frequencies(lengths, probs, "splice lengths");
  // The cut at max_lines.
  for (int i = 0; i < 1000; ++i) {
    const Program out = cross_programs(first, second, 4, rng);
    ASSERT_LE(out.lines.size(), 4u);
    ASSERT_TRUE(is_splice(out, first, second, 4));
  }
}

// Five root teams of three edges each (every edge its own program) and params where a mutation
// deletes exactly one edge and adds exactly one (the first of each is certain): a plain child
// keeps three edges; with pTeamCrossover 1 and maxOutgoingEdges 6, a child of two different
// parents starts from their six edges and keeps six, one of the same parent twice keeps three.
TEST(Crossover, PopulateWithTeamCrossover) {
  TrainParams p = testing::params_in(EvolutionMode::kTpgExplain);
  p.tpg.pEdgeDeletion = 0;
  p.tpg.pEdgeAddition = 0;
  p.tpg.pEdgeDestinationChange = 0;
  p.tpg.maxOutgoingEdges = 6;
  p.tpg.nbRoots = 5 + 4000;
  const Archive empty_archive(0);
  for (const double crossover : {0.0, 1.0}) {
    p.pTeamCrossover = crossover;
    Population pop;
    pop.graph.nb_registers = 16;
    pop.graph.nb_constants = 5;
    pop.graph.observation_size = 72;
    for (int a = 0; a < 4; ++a) pop.graph.actions.push_back({a, std::to_string(a)});
    for (std::uint32_t t = 0; t < 5; ++t) {
      Team team;
      for (std::uint32_t e = 0; e < 3; ++e)
        team.edges.push_back(edge_to_action(
            pop.add_program(tagged_program(2, static_cast<std::uint16_t>(3 * t + e))), e));
      pop.add_team(std::move(team));
    }
    Rng rng(13);
    populate(pop, p, empty_archive, rng);
    std::vector<long> sizes(2, 0);  // 3 edges, 6 edges
    for (std::size_t t = 5; t < pop.graph.teams.size(); ++t) {
      const std::size_t n = pop.graph.teams[t].edges.size();
      ASSERT_TRUE(n == 3 || n == 6) << n;
      ++sizes[n == 6];
    }
    if (crossover == 0) {
      EXPECT_EQ(sizes[1], 0);
    } else {
      expect_frequencies(sizes, {0.2, 0.8}, "children of one parent twice / of two parents");
    }
  }
}

// With pProgramCrossover 1 and a mutation that only re-draws a constant, each mutated program's
// lines are a splice of its own program and one of the graph's; with 0, they are its own.
TEST(Crossover, MutateTeamWithProgramCrossover) {
  TrainParams p = testing::params_in(EvolutionMode::kTpgExplain);
  p.tpg.maxOutgoingEdges = 2;  // a two-edge team loses and gains none
  p.tpg.pEdgeDestinationChange = 0;
  p.tpg.pProgramMutation = 0.5;
  p.prog.pAdd = p.prog.pDelete = p.prog.pMutate = p.prog.pSwap = 0;
  p.prog.pConstantMutation = 1;
  const Archive empty_archive(0);
  for (const double crossover : {0.0, 1.0}) {
    p.pProgramCrossover = crossover;
    Rng rng(14);
    int mutated = 0, spliced = 0;
    for (int draw = 0; draw < 400; ++draw) {
      Population pop;
      pop.graph.nb_registers = 16;
      pop.graph.nb_constants = 5;
      pop.graph.observation_size = 72;
      pop.graph.actions.push_back({0, "0"});
      std::vector<Program> originals;
      for (std::uint16_t t = 0; t < 2; ++t) {
        Team team;
        for (std::uint16_t e = 0; e < 2; ++e) {
          originals.push_back(tagged_program(4, static_cast<std::uint16_t>(8 * (2 * t + e))));
          team.edges.push_back(edge_to_action(pop.add_program(originals.back()), 0));
        }
        pop.add_team(std::move(team));
      }
      const std::vector<std::uint32_t> preexisting{0, 1};
      const std::uint32_t child = pop.add_team(pop.graph.teams[0]);
      mutate_team(pop, child, preexisting, p, empty_archive, rng);
      for (std::size_t e = 0; e < 2; ++e) {
        const Program& now = pop.graph.programs[pop.graph.teams[child].edges[e].program];
        const Program& source = originals[e];
        if (pop.graph.teams[child].edges[e].program == static_cast<std::uint32_t>(e)) continue;
        ++mutated;
        if (crossover == 0) {
          ASSERT_EQ(now.lines, source.lines);
          continue;
        }
        // The donor is any program of the graph when it was drawn: the originals, or the
        // program the child's first edge got just before.
        const std::uint32_t index = pop.graph.teams[child].edges[e].program;
        bool any = false;
        for (std::uint32_t d = 0; d < index; ++d)
          any = any || is_splice(now, source, pop.graph.programs[d], 96);
        ASSERT_TRUE(any);
        spliced += now.lines != source.lines;
      }
    }
    ASSERT_GT(mutated, 300);
    if (crossover > 0) {
      EXPECT_GT(spliced, mutated / 2);
    }
  }
}

}  // namespace
}  // namespace tpgx::tpg
