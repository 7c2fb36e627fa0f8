#include "core/tpg/evolution/program_mutation.hpp"

#include <utility>

#include "core/tpg/evolution/random_index.hpp"

namespace tpgx::tpg {

namespace {

Operand random_operand(const ProgramShape& s, Rng& rng) {
  // Sources: registers, constants (when there are any), the observation.
  const int nb_sources = s.nb_constants > 0 ? 3 : 2;
  int source = uniform_below<int>(rng, nb_sources);
  if (nb_sources == 2 && source == 1) source = kObservation;
  Operand o;
  o.source = static_cast<std::uint8_t>(source);
  const int size = source == kRegisters   ? s.nb_registers
                   : source == kConstants ? s.nb_constants
                                          : s.observation_size;
  o.location = static_cast<std::uint16_t>(uniform_below<int>(rng, size));
  return o;
}

double random_constant(const ProgramMutationParams& p, Rng& rng) {
  return rng.uniform(p.minConstValue, p.maxConstValue);
}
}  // namespace

Line random_line(const ProgramShape& s, Rng& rng) {
  Line line;
  line.instruction = static_cast<std::uint8_t>(uniform_below<int>(rng, s.nb_instructions));
  line.destination = static_cast<std::uint8_t>(uniform_below<int>(rng, s.nb_registers));
  for (Operand& o : line.operands) o = random_operand(s, rng);
  return line;
}

Program random_program(const ProgramShape& s, const ProgramMutationParams& p, Rng& rng) {
  Program prog;
  const int n = 1 + uniform_below<int>(rng, p.maxProgramSize);
  prog.lines.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) prog.lines.push_back(random_line(s, rng));
  for (int i = 0; i < s.nb_constants; ++i) prog.constants.push_back(random_constant(p, rng));
  return prog;
}

void mutate_program(Program& prog, const ProgramShape& s, const ProgramMutationParams& p,
                    Rng& rng) {
  bool changed = false;
  while (!changed) {
    auto& lines = prog.lines;
    if (lines.size() > 1 && rng.chance(p.pDelete)) {
      lines.erase(lines.begin() + uniform_below<int>(rng, static_cast<int>(lines.size())));
      changed = true;
    }
    if (static_cast<int>(lines.size()) < p.maxProgramSize && rng.chance(p.pAdd)) {
      const int at = uniform_below<int>(rng, static_cast<int>(lines.size()) + 1);
      lines.insert(lines.begin() + at, random_line(s, rng));
      changed = true;
    }
    if (!lines.empty() && rng.chance(p.pMutate)) {
      Line& line = lines[static_cast<std::size_t>(uniform_below<int>(rng, static_cast<int>(lines.size())))];
      // One field: instruction, destination, or one operand's source/location.
      const int field = uniform_below<int>(rng, 2 + 2 * kMaxOperands);
      if (field == 0) {
        line.instruction = static_cast<std::uint8_t>(uniform_below<int>(rng, s.nb_instructions));
      } else if (field == 1) {
        line.destination = static_cast<std::uint8_t>(uniform_below<int>(rng, s.nb_registers));
      } else {
        Operand& o = line.operands[(field - 2) / 2];
        if ((field - 2) % 2 == 0) {
          o = random_operand(s, rng);
        } else {
          const int size = o.source == kRegisters   ? s.nb_registers
                           : o.source == kConstants ? s.nb_constants
                                                    : s.observation_size;
          o.location = static_cast<std::uint16_t>(uniform_below<int>(rng, size));
        }
      }
      changed = true;
    }
    if (lines.size() > 1 && rng.chance(p.pSwap)) {
      const int i = uniform_below<int>(rng, static_cast<int>(lines.size()));
      const int j = uniform_below<int>(rng, static_cast<int>(lines.size()));
      std::swap(lines[static_cast<std::size_t>(i)], lines[static_cast<std::size_t>(j)]);
      changed = changed || i != j;
    }
    if (!prog.constants.empty() && rng.chance(p.pConstantMutation)) {
      prog.constants[static_cast<std::size_t>(
          uniform_below<int>(rng, static_cast<int>(prog.constants.size())))] = random_constant(p, rng);
      changed = true;
    }
  }
}

}  // namespace tpgx::tpg
