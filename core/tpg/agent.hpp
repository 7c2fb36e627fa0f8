#pragma once
// The agent: a TPG as a plain value (like MuJoCo's mjModel). Programs, teams, edges, actions and
// roots are flat vectors addressed by integer ids; nothing here changes during a decision. The
// mutable execution side (registers, bid cache) is DecisionState in decision.hpp.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/tpg/instruction_set.hpp"

namespace tpgx::tpg {

// Operand sources, as in GEGELATI: registers, the program's constants, then data sources.
enum Source : std::uint8_t { kRegisters = 0, kConstants = 1, kObservation = 2 };

struct Operand {
  std::uint8_t source = kRegisters;
  std::uint16_t location = 0;  // taken modulo the size of its source at execution
  bool operator==(const Operand&) const = default;
};

struct Line {
  std::uint8_t instruction = 0;    // index into Agent::instruction_names
  std::uint8_t destination = 0;    // register index (< nb_registers)
  Operand operands[kMaxOperands];  // unused slots (unary instructions) are kept, never read
  bool operator==(const Line&) const = default;
};

struct Program {
  std::vector<Line> lines;
  std::vector<double> constants;  // nb_constants values
  bool operator==(const Program&) const = default;
};

// A vertex: a team or an action vertex.
struct VertexRef {
  enum Kind : std::uint8_t { kTeam = 0, kAction = 1 };
  Kind kind = kTeam;
  std::uint32_t index = 0;  // into Agent::teams or Agent::actions
  bool is_team() const { return kind == kTeam; }
  bool operator==(const VertexRef&) const = default;
  // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 misreads a defaulted <=>
  auto operator<=>(const VertexRef&) const = default;
};

struct Edge {
  std::uint32_t program = 0;
  VertexRef destination;
  bool operator==(const Edge&) const = default;
};

struct Team {
  std::vector<Edge> edges;  // in order: ties go to the last edge
  bool operator==(const Team&) const = default;
};

struct ActionVertex {
  int id = 0;         // the environment's action index
  std::string label;  // e.g. "fwd 0.6 m/s"
  bool operator==(const ActionVertex&) const = default;
};

struct Agent {
  std::vector<std::string> instruction_names = study_instruction_names();
  int nb_registers = 16;
  int nb_constants = 5;
  int observation_size = 72;
  std::vector<ActionVertex> actions;
  std::vector<Program> programs;
  std::vector<Team> teams;
  std::vector<VertexRef> roots;  // decision entry points, in a stable order
  nlohmann::json provenance =
      nlohmann::json::object();  // how it was made (see docs/agent-format.md)

  // Structural equality (provenance excluded).
  bool same_graph(const Agent& other) const;
};

// Checks every invariant (ids in range, operand sources, registers, acyclicity, instruction
// names, arity). Throws std::invalid_argument with a message naming what is wrong.
void validate_agent(const Agent& agent);

// Vertices without incoming edges: teams in index order, then actions in index order (GEGELATI's
// root order after a .dot import).
std::vector<VertexRef> compute_roots(const Agent& agent);

// Teams in an order where every team comes after all teams that point to it (sources first).
std::vector<std::uint32_t> topological_team_order(const Agent& agent);

// Keeps only what `root` can reach (teams, programs and action vertices, renumbered in order of
// their old index); the result has this one root.
Agent extract_policy(const Agent& agent, VertexRef root);
// The same for several roots at once: what any of them reaches; they stay the roots, in order.
Agent extract_reachable(const Agent& agent, const std::vector<VertexRef>& roots);

}  // namespace tpgx::tpg
