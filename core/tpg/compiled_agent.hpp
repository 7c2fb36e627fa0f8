#pragma once
// The execution form of an agent: flat arrays of effective lines with operands resolved to
// offsets into one memory block per thread ([registers | constant pool]) or into the observation
// (read in place), so the interpreter is a single switch over plain structs with no allocation
// and no virtual call.
#include <cstdint>
#include <iterator>
#include <vector>

#include "core/tpg/agent.hpp"

namespace tpgx::tpg {

// Bits of ExecLine::forward: the operand is the previous line's result. The interpreter then
// takes it from a machine register instead of reloading what was just stored, which takes the
// store-to-load round trip (several cycles) off the dependency chain of chained lines.
inline constexpr std::uint8_t kForwardA = 1, kForwardB = 2;

struct ExecLine {
  Opcode op;
  std::uint8_t destination;  // register index == memory offset
  std::uint8_t forward;      // kForwardA | kForwardB (b only for binary instructions)
  std::uint8_t dispatch;     // the interpreter's handler for this line (and maybe the next)
  std::uint32_t a, b;        // operands (b == a for unary instructions), see kObservationOperand
};

// Operand encoding: a memory offset (registers, then the constant pool), or, with this bit set,
// an index into the observation, which the interpreter reads in place (no copy per decision).
inline constexpr std::uint32_t kObservationOperand = 0x80000000u;

// Handler of one line: opcode and forwarding bits together, so choosing where operands come
// from costs no branch beyond the one dispatch jump.
constexpr unsigned single_dispatch(Opcode op, unsigned forward) {
  return static_cast<unsigned>(op) * 4u + forward;
}

// Fused pairs. An interpreter's cost on evolved code is mostly mispredicted dispatch jumps (the
// order of instructions is random), so two consecutive lines of cheap arithmetic, where the
// second reads the first's result as operand a, share one dispatch: half the jumps. The list
// holds names only; each pair runs exactly the single-line expressions.
#define TPGX_FUSABLE(X) X(minus) X(add) X(mult) X(div) X(max) X(relu)
#define TPGX_FUSABLE_WITH(X, first) \
  X(first, minus) X(first, add) X(first, mult) X(first, div) X(first, max) X(first, relu)
inline constexpr unsigned kFusableCount = 6;
inline constexpr unsigned kPairDispatchBase = 4u * kOpcodeCount;

// Position of op in TPGX_FUSABLE, or -1.
constexpr int fusable_index(Opcode op) {
  int i = 0;
#define TPGX_FUSABLE_INDEX(name)    \
  if (op == Opcode::name) return i; \
  ++i;
  TPGX_FUSABLE(TPGX_FUSABLE_INDEX)
#undef TPGX_FUSABLE_INDEX
  return -1;
}

// The two fusable lists agree with each other and with kFusableCount (a pair's handler index is
// computed from TPGX_FUSABLE, its code is generated from TPGX_FUSABLE_WITH).
constexpr bool fusable_lists_agree() {
  constexpr Opcode listed[] = {
#define TPGX_FUSABLE_LISTED(name) Opcode::name,
      TPGX_FUSABLE(TPGX_FUSABLE_LISTED)
#undef TPGX_FUSABLE_LISTED
  };
  constexpr Opcode paired[] = {
#define TPGX_FUSABLE_PAIRED(first, second) Opcode::second,
      TPGX_FUSABLE_WITH(TPGX_FUSABLE_PAIRED, minus)
#undef TPGX_FUSABLE_PAIRED
  };
  if (std::size(listed) != kFusableCount || std::size(paired) != kFusableCount) return false;
  for (unsigned i = 0; i < kFusableCount; ++i)
    if (listed[i] != paired[i] || fusable_index(listed[i]) != static_cast<int>(i)) return false;
  return true;
}
static_assert(fusable_lists_agree(), "TPGX_FUSABLE, TPGX_FUSABLE_WITH and kFusableCount differ");

// Every handler index fits ExecLine::dispatch.
static_assert(kPairDispatchBase + 2 * kFusableCount * kFusableCount <= 256);

// Handler of a fused pair: first line with forward 0 or kForwardA, second with kForwardA only.
constexpr unsigned pair_dispatch(Opcode first, unsigned first_forward, Opcode second) {
  return kPairDispatchBase +
         (static_cast<unsigned>(fusable_index(first)) * 2u + first_forward) * kFusableCount +
         static_cast<unsigned>(fusable_index(second));
}
struct ExecProgram {
  std::uint32_t first_line, line_count;  // effective lines only
  std::uint32_t first_read, read_count;  // read set, in CompiledAgent::read_pool
  std::uint32_t total_lines;             // lines including introns (for reports)
  // Registers the effective lines read before writing them (and r0 when never written): only
  // these need the reset to 0 before a run, the others are overwritten first.
  std::uint32_t first_zero, zero_count;  // in CompiledAgent::zero_pool
};

struct ExecTeam {
  std::uint32_t first_edge, edge_count;
};

// Destination encoding: the top bit marks an action vertex.
inline constexpr std::uint32_t kActionBit = 0x80000000u;

struct ExecEdge {
  std::uint32_t program;
  std::uint32_t destination;  // team index, or kActionBit | action vertex index
};

struct CompiledAgent {
  std::uint32_t nb_registers = 0;
  std::uint32_t observation_size = 0;
  std::uint32_t memory_size = 0;  // registers + constant pool
  std::vector<ExecLine> lines;
  std::vector<ExecProgram> programs;
  std::vector<std::uint16_t> read_pool;
  std::vector<std::uint8_t> zero_pool;
  std::vector<ExecTeam> teams;
  std::vector<ExecEdge> edges;
  std::vector<int> action_ids;        // action vertex -> environment action id
  std::vector<double> constant_pool;  // copied into every DecisionState once
  std::vector<VertexRef> roots;
};

// A memory block for run_program: registers (zero) followed by the constant pool.
std::vector<double> make_memory(const CompiledAgent& agent);

// Builds the execution form (runs the intron analysis once). The agent must be valid.
CompiledAgent compile_agent(const Agent& agent);

}  // namespace tpgx::tpg
