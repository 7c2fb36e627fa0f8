#pragma once
// The floor under bit-exact execution of evolved programs: their libm calls alone (exp, log,
// cos, sin, tan on recorded arguments), grouped by function so that nothing but direct calls
// remains (no dispatch, no dependency chain). Exact GEGELATI results need glibc's own functions,
// so no form of the programs can run faster than these calls.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/tpg/instruction_set.hpp"

namespace tpgx::bench {

// arguments[op]: the recorded arguments of instruction `op`, one call each.
inline void call_libm_grouped(const std::vector<std::vector<double>>& arguments) {
  const auto each = [&arguments](tpg::Opcode op, auto f) {
    for (double x : arguments[static_cast<std::size_t>(op)]) benchmark::DoNotOptimize(f(x));
  };
  each(tpg::Opcode::exp, [](double x) { return std::exp(x); });
  each(tpg::Opcode::ln, [](double x) { return std::log(x); });
  each(tpg::Opcode::cos, [](double x) { return std::cos(x); });
  each(tpg::Opcode::sin, [](double x) { return std::sin(x); });
  each(tpg::Opcode::tan, [](double x) { return std::tan(x); });
}

}  // namespace tpgx::bench
