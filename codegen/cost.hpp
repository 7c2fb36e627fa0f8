#pragma once
// The worst case of one decision of the generated code, over every path from an emitted root to
// an action: teams visited, programs run, arithmetic lines and libm calls (counted apart: on a
// Cortex-M4 a double exp or log costs far more than an add).
#include <cstdint>

#include "codegen/c_library.hpp"

namespace tpgx::codegen {

struct DecisionCost {
  std::uint64_t teams = 0, programs = 0, arithmetic_lines = 0, libm_calls = 0;
};

struct WorstCase {
  DecisionCost worst;  // each figure maximised over the paths on its own
  // true: every path enumerated, a program shared along a path counted once (as it runs);
  // false: too many paths, the figures are a longest-path bound that counts it per team.
  bool exact = false;
  std::uint64_t paths = 0;  // root-to-action paths (saturates at UINT64_MAX)
};

// Paths are enumerated up to `enumerate_limit`; beyond it the longest-path bound is used.
WorstCase worst_case(const GeneratedLibrary& library, std::uint64_t enumerate_limit = 1u << 20);

}  // namespace tpgx::codegen
