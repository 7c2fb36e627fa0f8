#pragma once
// The instructions the engine knows: one X-macro list is the single place to add one. Each entry
// is (name, arity, expression over doubles a and b). What an agent may use is its own list of
// names (Agent::instruction_names, saved in its file); the study's set is the explicit list
// kStudyInstructions below, apart from this one, so adding an opcode (anywhere in the list)
// changes no saved agent, no content hash and no training run (tests/tpg/test_instruction_set.cpp
// builds the engine with an extra opcode and compares).
#include <cmath>
#include <cstdint>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tpgx::tpg {

#define TPGX_INSTRUCTIONS(X)    \
  X(minus, 2, a - b)            \
  X(add, 2, a + b)              \
  X(mult, 2, a* b)              \
  X(div, 2, a / b)              \
  X(max, 2, (a < b) ? b : a)    \
  X(exp, 1, std::exp(a))        \
  X(ln, 1, std::log(a))         \
  X(cos, 1, std::cos(a))        \
  X(sin, 1, std::sin(a))        \
  X(tan, 1, std::tan(a))        \
  X(relu, 1, (a > 0) ? a : 0.0) \
  X(min, 2, (b < a) ? b : a)    \
  TPGX_EXTRA_INSTRUCTIONS(X)

// Empty: a build may append opcodes here (the extra-opcode test does) without editing this file.
#ifndef TPGX_EXTRA_INSTRUCTIONS
#define TPGX_EXTRA_INSTRUCTIONS(X)
#endif

// min is not the study's: a params file's "instructions" may add it (docs/training.md). Its NaN
// rule mirrors max's: min(a, NaN) = a, min(NaN, b) = NaN.

// Opcodes of every instruction the engine knows (an agent's instruction set names a subset).
enum class Opcode : std::uint8_t {
#define TPGX_OPCODE(name, arity, expr) name,
  TPGX_INSTRUCTIONS(TPGX_OPCODE)
#undef TPGX_OPCODE
      count
};

inline constexpr int kMaxOperands = 2;
inline constexpr int kOpcodeCount = static_cast<int>(Opcode::count);

// Name and arity of an opcode.
std::string_view opcode_name(Opcode op);
int opcode_arity(Opcode op);
std::optional<Opcode> opcode_from_name(std::string_view name);

// The study's 11 instructions in the study's order: the indices its GEGELATI .dot files use and
// the set every training run starts from. Fixed for good: never derived from TPGX_INSTRUCTIONS.
inline constexpr Opcode kStudyInstructions[] = {
    Opcode::minus, Opcode::add, Opcode::mult, Opcode::div, Opcode::max, Opcode::exp,
    Opcode::ln,    Opcode::cos, Opcode::sin,  Opcode::tan, Opcode::relu};
static_assert(std::size(kStudyInstructions) == 11);

// kStudyInstructions as names.
const std::vector<std::string>& study_instruction_names();

// Applies one instruction (used by tools and tests; the interpreter inlines its own switch).
double apply_opcode(Opcode op, double a, double b);

}  // namespace tpgx::tpg
