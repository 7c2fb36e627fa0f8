#pragma once
// One program as a C function: its effective lines in order, one `const` variable per line that
// depends on the observation. Lines whose operands are all known at generation (unwritten
// registers read as 0, the program's constants) are computed here with the engine's own
// arithmetic and libm, so the C compiler never folds a libm call of its own (its folding
// rounds correctly where glibc may not, which could flip a comparison).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/tpg/agent.hpp"

namespace tpgx::codegen {

// The arithmetic of the generated code. kDouble decides as the engine does; kFloat is the
// single-precision variant for FPUs without double support (it can decide differently).
enum class Precision { kDouble, kFloat };

std::string_view c_type(Precision precision);  // "double" or "float"

// A C literal of exactly `value` in `precision` (hexadecimal, INFINITY, NAN).
std::string c_literal(double value, Precision precision);

// Whether the instruction calls libm (exp, log, cos, sin, tan) rather than plain arithmetic.
bool is_libm_call(tpg::Opcode op);

// One instruction of the engine applied in `precision` (kDouble is tpg::apply_opcode itself).
double apply_in(tpg::Opcode op, double a, double b, Precision precision);

struct CProgram {
  std::uint32_t program = 0;  // index into Agent::programs
  bool constant = false;      // the raw bid is known at generation: no function is emitted
  double constant_bid = 0.0;  // that bid (in `precision`, widened), NaN included
  std::string function_name;  // PREFIX_p<program> when not constant
  std::string definition;     // the C function, empty when constant
  std::uint32_t total_lines = 0, effective_lines = 0;  // as the engine counts them
  std::uint32_t operations = 0;                        // effective lines computed at run time
  std::uint32_t libm_calls = 0;                        // of which calls into libm
};

// Emits program `program` of `agent`: `static T PREFIX_p<n>(const T* in)`, registers zeroed and
// operands read as the engine reads them (locations modulo their source's size, unary
// instructions ignoring their second operand), intron lines left out.
CProgram emit_program(const tpg::Agent& agent, std::uint32_t program, const std::string& prefix,
                      Precision precision);

}  // namespace tpgx::codegen
