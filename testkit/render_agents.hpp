#pragma once
// Agents for the render tests and benchmarks (each program reads chosen beams), built in code so
// they run without fixtures.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/forest/actions.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent.hpp"
#include "core/util/rng.hpp"

namespace tpgx::testkit {

// A program whose effective lines read `beams` (r0 = sum of them), after one intron line.
inline tpg::Program program_reading(const std::vector<std::uint16_t>& beams) {
  using tpg::Line;
  using tpg::Operand;
  tpg::Program p;
  p.constants.assign(5, 1.0);
  p.lines.push_back(
      Line{2, 3, {Operand{tpg::kRegisters, 1}, Operand{tpg::kRegisters, 2}}});  // r3: intron
  for (std::size_t i = 0; i < beams.size(); ++i) {
    const Operand first =
        i == 0 ? Operand{tpg::kObservation, beams[0]} : Operand{tpg::kRegisters, 0};
    p.lines.push_back(Line{1, 0, {first, Operand{tpg::kObservation, beams[i]}}});  // r0 += beam
  }
  return p;
}

inline tpg::VertexRef team(std::uint32_t t) { return {tpg::VertexRef::kTeam, t}; }
inline tpg::VertexRef action(std::uint32_t a) { return {tpg::VertexRef::kAction, a}; }

// Four labelled actions (fwd, left, back, right at the lowest speed), with `teams` teams.
inline tpg::Agent empty_agent() {
  tpg::Agent agent;
  const forest::ForestConfig config;
  for (int id : {0, 10, 20, 30}) agent.actions.push_back({id, forest::action_label(config, id)});
  return agent;
}

// Roots T0 and T3. T0 -> {T1 (P0), A0 (P1)}; T1 -> {A1 (P2), A2 (P3), T2 (P4)};
// T2 -> {A0 (P5), A3 (P6)}; T3 -> {T1 (P1), A3 (P7)}: 4 teams, 4 actions, 9 edges; T0 reaches
// T0-T2 and all four actions (7 edges).
inline tpg::Agent small_agent() {
  tpg::Agent agent = empty_agent();
  const std::vector<std::vector<std::uint16_t>> reads = {
      {18, 20}, {0}, {5, 6, 7}, {}, {40, 41, 42, 43, 50, 60, 70}, {1}, {2, 3}, {9}};
  for (const auto& r : reads) agent.programs.push_back(program_reading(r));
  agent.teams = {
      {{{0, team(1)}, {1, action(0)}}},
      {{{2, action(1)}, {3, action(2)}, {4, team(2)}}},
      {{{5, action(0)}, {6, action(3)}}},
      {{{1, team(1)}, {7, action(3)}}},
  };
  agent.roots = tpg::compute_roots(agent);
  return agent;
}

// A layered random graph of `teams` teams, every team reachable from T0: team i > 0 is a child
// of team (i - 1) / 2, and each team also points to two random later teams and two actions.
inline tpg::Agent synthetic_agent(std::uint32_t teams, std::uint64_t seed) {
  tpg::Agent agent = empty_agent();
  Rng rng(seed);
  const auto new_program = [&] {
    std::vector<std::uint16_t> beams;
    for (int i = 0; i < 3; ++i) beams.push_back(static_cast<std::uint16_t>(rng.below(72)));
    std::sort(beams.begin(), beams.end());
    agent.programs.push_back(program_reading(beams));
    return static_cast<std::uint32_t>(agent.programs.size() - 1);
  };
  agent.teams.resize(teams);
  for (std::uint32_t t = 0; t < teams; ++t) {
    auto& edges = agent.teams[t].edges;
    for (std::uint32_t child : {2 * t + 1, 2 * t + 2})
      if (child < teams) edges.push_back({new_program(), team(child)});
    for (int i = 0; i < 2 && t + 1 < teams; ++i)
      edges.push_back(
          {new_program(), team(t + 1 + static_cast<std::uint32_t>(rng.below(teams - t - 1)))});
    for (int i = 0; i < 2; ++i)
      edges.push_back({new_program(), action(static_cast<std::uint32_t>(rng.below(4)))});
  }
  agent.roots = tpg::compute_roots(agent);
  return agent;
}

}  // namespace tpgx::testkit
