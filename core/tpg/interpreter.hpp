#pragma once
// The program interpreter: the engine's inner loop over a flat memory block; registers are
// zeroed before each program, as GEGELATI does. One dispatch jump per line, or per fused pair
// of lines (see TPGX_FUSABLE); operands forwarded from the previous line stay in a register.
#include <algorithm>
#include <cmath>

#include "core/tpg/compiled_agent.hpp"

namespace tpgx::tpg {

// The value of one instruction; with Op a constant, the switch folds away.
template <Opcode Op>
inline double instruction_value(double a, [[maybe_unused]] double b) {
  switch (Op) {
#define TPGX_VALUE_CASE(name, arity, expr) \
  case Opcode::name:                       \
    return (expr);
    TPGX_INSTRUCTIONS(TPGX_VALUE_CASE)
#undef TPGX_VALUE_CASE
    default:
      return 0.0;
  }
}

// Runs one program and returns its raw result (register 0), NaN included. Equivalent to zeroing
// every register first: only the registers read before written are zeroed.
inline double run_program(const CompiledAgent& agent, const ExecProgram& program, double* memory,
                          const double* observation) {
  // An operand's base is chosen by its top bit without a branch (which would mispredict on
  // evolved code): the two bases sit in a little array.
  const double* const bases[2] = {memory, observation};
  const auto operand = [&bases](std::uint32_t x) {
    return bases[x >> 31][x & ~kObservationOperand];
  };
  const std::uint8_t* zero = agent.zero_pool.data() + program.first_zero;
  for (std::uint32_t i = 0; i < program.zero_count; ++i) memory[zero[i]] = 0.0;
  const ExecLine* line = agent.lines.data() + program.first_line;
  const ExecLine* const end = line + program.line_count;
  double prev = 0.0;  // the previous line's result (see kForwardA)
  while (line != end) {
    switch (line->dispatch) {
      // One line: four handlers per instruction, one per forwarding pattern.
#define TPGX_SINGLE(name, forward, a_value, b_value)          \
  case single_dispatch(Opcode::name, forward):                \
    prev = instruction_value<Opcode::name>(a_value, b_value); \
    memory[line->destination] = prev;                         \
    line += 1;                                                \
    break;
#define TPGX_SINGLES(name, arity, expr)                    \
  TPGX_SINGLE(name, 0, operand(line->a), operand(line->b)) \
  TPGX_SINGLE(name, kForwardA, prev, operand(line->b))     \
  TPGX_SINGLE(name, kForwardB, operand(line->a), prev)     \
  TPGX_SINGLE(name, kForwardA | kForwardB, prev, prev)
      TPGX_INSTRUCTIONS(TPGX_SINGLES)
#undef TPGX_SINGLES
#undef TPGX_SINGLE
      // Two lines; the second's operand a is the first's result.
#define TPGX_PAIR(first, second, forward, a_value)                      \
  case pair_dispatch(Opcode::first, forward, Opcode::second):           \
    prev = instruction_value<Opcode::first>(a_value, operand(line->b)); \
    memory[line->destination] = prev;                                   \
    prev = instruction_value<Opcode::second>(prev, operand(line[1].b)); \
    memory[line[1].destination] = prev;                                 \
    line += 2;                                                          \
    break;
#define TPGX_PAIRS_OF(first, second)            \
  TPGX_PAIR(first, second, 0, operand(line->a)) \
  TPGX_PAIR(first, second, kForwardA, prev)
#define TPGX_PAIRS(first) TPGX_FUSABLE_WITH(TPGX_PAIRS_OF, first)
      TPGX_FUSABLE(TPGX_PAIRS)
#undef TPGX_PAIRS
#undef TPGX_PAIRS_OF
#undef TPGX_PAIR
      default:
        line += 1;  // unreachable: compile_agent sets every dispatch index
        break;
    }
  }
  return memory[0];
}

}  // namespace tpgx::tpg
