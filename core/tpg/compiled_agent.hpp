#pragma once
// The execution form of an agent: flat arrays of effective lines with operands resolved to
// offsets into one memory block per thread ([registers | observation | constant pool]), so the
// interpreter is a single switch over plain structs with no allocation and no virtual call.
#include <cstdint>
#include <vector>

#include "core/tpg/agent.hpp"

namespace tpgx::tpg {

struct ExecLine {
  Opcode op;
  std::uint8_t destination;  // register index == memory offset
  std::uint32_t a, b;        // memory offsets of the operands (b == a for unary instructions)
};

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
  std::uint32_t observation_base = 0;  // == nb_registers
  std::uint32_t memory_size = 0;       // registers + observation + constant pool
  std::vector<ExecLine> lines;
  std::vector<ExecProgram> programs;
  std::vector<std::uint16_t> read_pool;
  std::vector<std::uint8_t> zero_pool;
  std::vector<ExecTeam> teams;
  std::vector<ExecEdge> edges;
  std::vector<int> action_ids;           // action vertex -> environment action id
  std::vector<double> constant_pool;     // copied into every DecisionState once
  std::vector<VertexRef> roots;
};

// Builds the execution form (runs the intron analysis once). The agent must be valid.
CompiledAgent compile_agent(const Agent& agent);

}  // namespace tpgx::tpg
