#include "testkit/synthetic_agent.hpp"

#include <algorithm>
#include <numeric>

#include "core/forest/actions.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/instruction_set.hpp"
#include "core/util/rng.hpp"

namespace tpgx::testkit {
namespace {

using tpg::Line;
using tpg::Operand;

tpg::Operand random_operand(Rng& rng, const tpg::Agent& agent) {
  const double u = rng.uniform01();
  if (u < 0.5)
    return {tpg::kObservation, static_cast<std::uint16_t>(rng.below(agent.observation_size))};
  if (u < 0.85) return {tpg::kRegisters, static_cast<std::uint16_t>(rng.below(agent.nb_registers))};
  return {tpg::kConstants, static_cast<std::uint16_t>(rng.below(agent.nb_constants))};
}

tpg::Program random_program(Rng& rng, const tpg::Agent& agent, int max_lines) {
  tpg::Program p;
  const int lines = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(max_lines)));
  for (int l = 0; l < lines; ++l) {
    Line line;
    line.instruction = static_cast<std::uint8_t>(rng.below(agent.instruction_names.size()));
    // Mostly register 0 or 1, so that many lines are effective.
    line.destination =
        static_cast<std::uint8_t>(rng.chance(0.6) ? rng.below(2) : rng.below(agent.nb_registers));
    for (auto& op : line.operands) op = random_operand(rng, agent);
    p.lines.push_back(line);
  }
  for (int c = 0; c < agent.nb_constants; ++c) p.constants.push_back(rng.uniform(-10, 10));
  return p;
}

tpg::Agent study_shaped_agent() {
  tpg::Agent agent;  // study defaults: instruction set, 16 registers, 5 constants, 72 inputs
  agent.provenance = {{"made_by", "tpgx::explain synthetic agent"}};
  return agent;
}

}  // namespace

tpg::Agent make_random_agent(std::uint64_t seed, const RandomAgentOptions& o) {
  Rng rng(hash_seq({0x5EED0A6E7ULL, seed}));
  tpg::Agent agent = study_shaped_agent();
  agent.observation_size = o.observation_size;
  if (o.every_instruction) {
    agent.instruction_names.clear();
    for (int op = 0; op < tpg::kOpcodeCount; ++op)
      agent.instruction_names.emplace_back(tpg::opcode_name(static_cast<tpg::Opcode>(op)));
  }
  agent.provenance["seed"] = seed;
  forest::ForestConfig config;
  config.nb_actions = o.env_actions;
  std::vector<int> ids(static_cast<std::size_t>(o.env_actions));
  std::iota(ids.begin(), ids.end(), 0);
  for (int i = 0; i < o.action_vertices; ++i) {
    std::swap(ids[i], ids[i + rng.below(ids.size() - i)]);
    agent.actions.push_back({ids[i], forest::action_label(config, ids[i])});
  }
  for (int t = 0; t < o.teams; ++t) {
    tpg::Team team;
    const int edges = o.min_edges + static_cast<int>(rng.below(o.max_edges - o.min_edges + 1));
    for (int e = 0; e < edges; ++e) {
      tpg::Edge edge;
      if (!agent.programs.empty() && rng.chance(o.shared_program)) {
        edge.program = static_cast<std::uint32_t>(rng.below(agent.programs.size()));
      } else {
        edge.program = static_cast<std::uint32_t>(agent.programs.size());
        agent.programs.push_back(random_program(rng, agent, o.max_lines));
      }
      const int later_teams = o.teams - 1 - t;
      if (later_teams > 0 && rng.chance(0.5)) {
        edge.destination = {
            tpg::VertexRef::kTeam,
            static_cast<std::uint32_t>(t + 1 + static_cast<int>(rng.below(later_teams)))};
      } else {
        edge.destination = {tpg::VertexRef::kAction,
                            static_cast<std::uint32_t>(rng.below(agent.actions.size()))};
      }
      team.edges.push_back(edge);
    }
    agent.teams.push_back(std::move(team));
  }
  agent.roots = tpg::compute_roots(agent);
  // Team 0 first: it is always a root (nothing points to it).
  return agent;
}

tpg::Agent make_cautious_agent() {
  tpg::Agent agent = study_shaped_agent();
  forest::ForestConfig config;
  auto action = [&](int id) {
    agent.actions.push_back({id, forest::action_label(config, id)});
    return tpg::VertexRef{tpg::VertexRef::kAction,
                          static_cast<std::uint32_t>(agent.actions.size() - 1)};
  };
  // Action ids: 10 * direction + (speed - 1); directions forward, left, backward, right.
  const tpg::VertexRef forward = action(0), left = action(10), backward = action(20),
                       right = action(30);
  auto program = [&](std::vector<Line> lines, double constant) {
    agent.programs.push_back({std::move(lines), std::vector<double>(agent.nb_constants, constant)});
    return static_cast<std::uint32_t>(agent.programs.size() - 1);
  };
  const Operand r0{tpg::kRegisters, 0}, c0{tpg::kConstants, 0};
  auto beam = [](int b) { return Operand{tpg::kObservation, static_cast<std::uint16_t>(b)}; };
  // Instruction indices of the study's set: 0 minus, 4 max.
  const std::uint32_t front_clear = program({{0, 0, {beam(18), c0}}}, 0.5);    // obs18 - 0.5
  const std::uint32_t front_blocked = program({{0, 0, {c0, beam(18)}}}, 0.5);  // 0.5 - obs18
  const std::uint32_t side_open = program({{4, 0, {beam(24), beam(12)}}, {0, 0, {c0, r0}}}, 0.9);
  const std::uint32_t left_score = program({{0, 0, {beam(36), beam(0)}}}, 0);   // left - right
  const std::uint32_t right_score = program({{0, 0, {beam(0), beam(36)}}}, 0);  // right - left
  agent.teams.push_back({{{front_clear, forward},
                          {side_open, {tpg::VertexRef::kTeam, 1}},
                          {front_blocked, backward}}});
  agent.teams.push_back({{{left_score, left}, {right_score, right}}});
  agent.roots = tpg::compute_roots(agent);
  return agent;
}

}  // namespace tpgx::testkit
