#pragma once
// Intron analysis: which lines can influence register 0, and which observation entries those
// effective lines read (the program's read set, which explain/ reports).
#include <cstdint>
#include <vector>

#include "core/tpg/agent.hpp"

namespace tpgx::tpg {

struct ProgramAnalysis {
  std::vector<char> effective;          // per line: 1 when the line can influence r0
  std::vector<std::uint16_t> read_set;  // sorted unique observation indices read by effective lines
  int effective_count = 0;
};

// One backward pass from {r0}: a line is effective when its destination is live; the destination
// then dies and the line's register operands (only those its arity reads) become live.
ProgramAnalysis analyse_program(const Agent& agent, const Program& program);

// Arity of each instruction of the agent's set, indexed like Line::instruction.
std::vector<int> instruction_arities(const Agent& agent);
// Opcodes of the agent's set, indexed like Line::instruction.
std::vector<Opcode> instruction_opcodes(const Agent& agent);

}  // namespace tpgx::tpg
