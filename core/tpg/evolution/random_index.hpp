#pragma once
// A uniform draw in [0, n) (n > 0) as the integer type a call site needs (a position in a
// container, a line, an operand): the one conversion of Rng::below the operator files share.
#include <cstdint>

#include "core/util/rng.hpp"

namespace tpgx::tpg {

template <class Int>
Int uniform_below(Rng& rng, std::uint64_t n) {
  return static_cast<Int>(rng.below(n));
}

}  // namespace tpgx::tpg
