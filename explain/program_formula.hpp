#pragma once
// A program as a formula: its effective lines folded into one expression over named inputs
// (`bid = max(b18, 0.31) * exp(s1)`), with subexpressions used more than once named (s1, s2, ...)
// and written once. Folding is symbolic execution of the lines the engine runs: registers start at
// 0, every line replaces its destination's expression, the result is register 0's. Only
// rewrites that give the same bits for every input are made (constant operations are computed
// with the engine's own instructions, x * 1 -> x, x - 0 -> x, ...), so evaluating the formula
// (evaluate_formula) gives the engine's bid bit for bit, NaN and infinities included.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/tpg/agent.hpp"
#include "explain/input_names.hpp"

namespace tpgx::explain {

struct FormulaNode {
  enum Kind : std::uint8_t { kConstant, kInput, kOperation };
  Kind kind = kConstant;
  tpg::Opcode op = tpg::Opcode::add;  // kOperation
  std::uint32_t a = 0, b = 0;         // kOperation: operand nodes (b == a for unary ones)
  double value = 0;                   // kConstant
  std::uint32_t input = 0;            // kInput: observation index
};

struct ProgramFormula {
  std::vector<FormulaNode> nodes;  // children before parents
  std::uint32_t result = 0;        // the node of register 0 after the last line
  // Operation nodes used more than once, in node order: definition k is named "s<k+1>".
  std::vector<std::uint32_t> shared;
  std::vector<std::uint32_t> inputs;  // the observation indices the formula reads, ascending
  std::size_t effective_lines = 0;
};

// Folds the effective lines of `program` of `agent`.
ProgramFormula program_formula(const tpg::Agent& agent, const tpg::Program& program);

// The formula's value on `observation` (the engine's instructions on numbers): the program's bid.
double evaluate_formula(const ProgramFormula& formula, const double* observation);

// A formula as text: definitions of the shared subexpressions first, then the bid.
struct FormulaText {
  struct Definition {
    std::string name, expression;
  };
  std::vector<Definition> definitions;
  std::string bid;
  // "s1 = ...; bid = ..." on one line.
  std::string one_line() const;
};
// Constants for reading (4 significant digits) or exact (the shortest text that reads back to
// the same double; "inf", "-inf", "nan"). Binary operators are spaced (`a - b`), a negative
// constant is written with its sign attached (`-2.5`), functions as `max(a, b)`, `exp(a)`.
FormulaText formula_text(const ProgramFormula& formula, const InputNames& names, bool exact);

// {"bid": exact text, "definitions": [[name, exact text], ...], "inputs": [...]}; readers round
// the constants themselves. `text` (rounded) is added when `with_rounded`.
nlohmann::ordered_json formula_json(const ProgramFormula& formula, const InputNames& names,
                                    bool with_rounded = true);

// The shortest text that reads back as the same double ("0.1", "1e+20", "inf", "nan").
std::string exact_number_text(double value);

}  // namespace tpgx::explain
