#pragma once
// The program interpreter: the engine's inner loop. One switch per effective line over a flat
// memory block; registers are zeroed before each program, as GEGELATI does.
#include <algorithm>
#include <cmath>

#include "core/tpg/compiled_agent.hpp"

namespace tpgx::tpg {

// Runs one program and returns its raw result (register 0), NaN included. Equivalent to zeroing
// every register first: only the registers read before written are zeroed.
inline double run_program(const CompiledAgent& agent, const ExecProgram& program, double* memory) {
  const std::uint8_t* zero = agent.zero_pool.data() + program.first_zero;
  for (std::uint32_t i = 0; i < program.zero_count; ++i) memory[zero[i]] = 0.0;
  const ExecLine* line = agent.lines.data() + program.first_line;
  const ExecLine* const end = line + program.line_count;
  for (; line != end; ++line) {
    const double a = memory[line->a];
    const double b = memory[line->b];
    double r;
    switch (line->op) {
#define TPGX_CASE(name, arity, expr) \
  case Opcode::name:                 \
    r = (expr);                      \
    break;
      TPGX_INSTRUCTIONS(TPGX_CASE)
#undef TPGX_CASE
      default:
        r = 0.0;
        break;
    }
    memory[line->destination] = r;
  }
  return memory[0];
}

}  // namespace tpgx::tpg
