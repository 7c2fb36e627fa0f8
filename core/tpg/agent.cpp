#include "core/tpg/agent.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tpgx::tpg {

bool Agent::same_graph(const Agent& o) const {
  return instruction_names == o.instruction_names && nb_registers == o.nb_registers &&
         nb_constants == o.nb_constants && observation_size == o.observation_size &&
         actions == o.actions && programs == o.programs && teams == o.teams && roots == o.roots;
}

namespace {
[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

void check_vertex(const Agent& a, VertexRef v, const std::string& where) {
  if (v.kind == VertexRef::kTeam) {
    if (v.index >= a.teams.size())
      bad(where + ": team " + std::to_string(v.index) + " does not exist (" +
          std::to_string(a.teams.size()) + " teams)");
  } else if (v.kind == VertexRef::kAction) {
    if (v.index >= a.actions.size())
      bad(where + ": action vertex " + std::to_string(v.index) + " does not exist (" +
          std::to_string(a.actions.size()) + " action vertices)");
  } else {
    bad(where + ": unknown vertex kind");
  }
}
}  // namespace

void validate_agent(const Agent& a) {
  if (a.nb_registers < 1 || a.nb_registers > 256) bad("nb_registers must be in [1, 256]");
  if (a.nb_constants < 0 || a.nb_constants > 65535) bad("nb_constants must be in [0, 65535]");
  if (a.observation_size < 1 || a.observation_size > 65535)
    bad("observation_size must be in [1, 65535]");
  if (a.instruction_names.empty() || a.instruction_names.size() > 256)
    bad("instruction_set must name 1 to 256 instructions");
  std::vector<int> arity;
  for (const auto& name : a.instruction_names) {
    auto op = opcode_from_name(name);
    if (!op) bad("instruction_set: unknown instruction '" + name + "'");
    arity.push_back(opcode_arity(*op));
  }
  for (std::size_t p = 0; p < a.programs.size(); ++p) {
    const Program& prog = a.programs[p];
    const std::string where = "program " + std::to_string(p);
    if (prog.constants.size() != static_cast<std::size_t>(a.nb_constants))
      bad(where + ": " + std::to_string(prog.constants.size()) + " constants, expected " +
          std::to_string(a.nb_constants));
    for (std::size_t l = 0; l < prog.lines.size(); ++l) {
      const Line& line = prog.lines[l];
      const std::string at = where + ", line " + std::to_string(l);
      if (line.instruction >= a.instruction_names.size())
        bad(at + ": instruction " + std::to_string(line.instruction) + " is not in the set");
      if (line.destination >= a.nb_registers)
        bad(at + ": destination register " + std::to_string(line.destination) +
            " >= " + std::to_string(a.nb_registers));
      for (int k = 0; k < arity[line.instruction]; ++k) {
        const Operand& op = line.operands[k];
        if (op.source > kObservation)
          bad(at + ": operand " + std::to_string(k) + " has unknown source " +
              std::to_string(op.source));
        if (op.source == kConstants && a.nb_constants == 0)
          bad(at + ": operand " + std::to_string(k) + " reads a constant but there are none");
      }
    }
  }
  for (std::size_t t = 0; t < a.teams.size(); ++t) {
    const std::string where = "team " + std::to_string(t);
    if (a.teams[t].edges.empty()) bad(where + ": has no outgoing edge");
    for (std::size_t e = 0; e < a.teams[t].edges.size(); ++e) {
      const Edge& edge = a.teams[t].edges[e];
      const std::string at = where + ", edge " + std::to_string(e);
      if (edge.program >= a.programs.size())
        bad(at + ": program " + std::to_string(edge.program) + " does not exist");
      check_vertex(a, edge.destination, at);
    }
  }
  if (a.roots.empty()) bad("roots: the agent has no root");
  for (std::size_t r = 0; r < a.roots.size(); ++r)
    check_vertex(a, a.roots[r], "root " + std::to_string(r));
  // Throws on a cycle.
  (void)topological_team_order(a);
}

std::vector<VertexRef> compute_roots(const Agent& a) {
  std::vector<char> team_in(a.teams.size(), 0), action_in(a.actions.size(), 0);
  for (const Team& t : a.teams)
    for (const Edge& e : t.edges)
      (e.destination.is_team() ? team_in : action_in)[e.destination.index] = 1;
  std::vector<VertexRef> roots;
  for (std::uint32_t i = 0; i < a.teams.size(); ++i)
    if (!team_in[i]) roots.push_back({VertexRef::kTeam, i});
  for (std::uint32_t i = 0; i < a.actions.size(); ++i)
    if (!action_in[i]) roots.push_back({VertexRef::kAction, i});
  return roots;
}

std::vector<std::uint32_t> topological_team_order(const Agent& a) {
  const std::size_t n = a.teams.size();
  std::vector<std::uint32_t> indegree(n, 0);
  for (const Team& t : a.teams)
    for (const Edge& e : t.edges)
      if (e.destination.is_team() && e.destination.index < n) ++indegree[e.destination.index];
  std::vector<std::uint32_t> order;
  order.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i)
    if (indegree[i] == 0) order.push_back(i);
  for (std::size_t head = 0; head < order.size(); ++head) {
    for (const Edge& e : a.teams[order[head]].edges) {
      if (!e.destination.is_team() || e.destination.index >= n) continue;
      if (--indegree[e.destination.index] == 0) order.push_back(e.destination.index);
    }
  }
  if (order.size() != n) {
    for (std::uint32_t i = 0; i < n; ++i)
      if (indegree[i] != 0) bad("the graph has a cycle through team " + std::to_string(i));
  }
  return order;
}

Agent extract_policy(const Agent& a, VertexRef root) { return extract_reachable(a, {root}); }

Agent extract_reachable(const Agent& a, const std::vector<VertexRef>& roots) {
  std::vector<char> team_keep(a.teams.size(), 0), action_keep(a.actions.size(), 0),
      program_keep(a.programs.size(), 0);
  std::vector<VertexRef> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    VertexRef v = stack.back();
    stack.pop_back();
    if (!v.is_team()) {
      action_keep[v.index] = 1;
      continue;
    }
    if (team_keep[v.index]) continue;
    team_keep[v.index] = 1;
    for (const Edge& e : a.teams[v.index].edges) {
      program_keep[e.program] = 1;
      stack.push_back(e.destination);
    }
  }
  auto renumber = [](const std::vector<char>& keep) {
    std::vector<std::uint32_t> map(keep.size(), UINT32_MAX);
    std::uint32_t next = 0;
    for (std::size_t i = 0; i < keep.size(); ++i)
      if (keep[i]) map[i] = next++;
    return map;
  };
  const auto team_map = renumber(team_keep), action_map = renumber(action_keep),
             program_map = renumber(program_keep);
  Agent out;
  out.instruction_names = a.instruction_names;
  out.nb_registers = a.nb_registers;
  out.nb_constants = a.nb_constants;
  out.observation_size = a.observation_size;
  out.provenance = a.provenance;
  for (std::size_t i = 0; i < a.actions.size(); ++i)
    if (action_keep[i]) out.actions.push_back(a.actions[i]);
  for (std::size_t i = 0; i < a.programs.size(); ++i)
    if (program_keep[i]) out.programs.push_back(a.programs[i]);
  auto map_vertex = [&](VertexRef v) {
    return VertexRef{v.kind, v.is_team() ? team_map[v.index] : action_map[v.index]};
  };
  for (std::size_t i = 0; i < a.teams.size(); ++i) {
    if (!team_keep[i]) continue;
    Team t;
    for (const Edge& e : a.teams[i].edges)
      t.edges.push_back({program_map[e.program], map_vertex(e.destination)});
    out.teams.push_back(std::move(t));
  }
  for (VertexRef r : roots) out.roots.push_back(map_vertex(r));
  return out;
}

}  // namespace tpgx::tpg
