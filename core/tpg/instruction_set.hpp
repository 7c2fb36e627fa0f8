#pragma once
// The instruction set: one X-macro list is the single place to add an instruction. Each entry is
// (name, arity, expression over doubles a and b). The order is the study's (GEGELATI .dot files
// use these indices), so the default set is exactly the study's 11 instructions.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tpgx::tpg {

#define TPGX_INSTRUCTIONS(X) \
  X(minus, 2, a - b)         \
  X(add, 2, a + b)           \
  X(mult, 2, a* b)           \
  X(div, 2, a / b)           \
  X(max, 2, (a < b) ? b : a) \
  X(exp, 1, std::exp(a))     \
  X(ln, 1, std::log(a))      \
  X(cos, 1, std::cos(a))     \
  X(sin, 1, std::sin(a))     \
  X(tan, 1, std::tan(a))     \
  X(relu, 1, (a > 0) ? a : 0.0)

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

// The study's instruction set in the study's order (as names).
const std::vector<std::string>& study_instruction_names();

// Applies one instruction (used by tools and tests; the interpreter inlines its own switch).
double apply_opcode(Opcode op, double a, double b);

}  // namespace tpgx::tpg
