#include "core/tpg/evolution/edge_mirror.hpp"

namespace tpgx::tpg {

Program mirrored_program(const Program& program, const EdgeMirror& mirror) {
  Program out = program;
  const auto size = static_cast<std::uint32_t>(mirror.input.size());
  for (Line& line : out.lines)
    for (Operand& o : line.operands)
      if (o.source == kObservation)
        o.location = static_cast<std::uint16_t>(mirror.input[o.location % size]);
  return out;
}

}  // namespace tpgx::tpg
