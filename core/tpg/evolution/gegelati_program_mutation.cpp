#include "core/tpg/evolution/gegelati_program_mutation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/tpg/evolution/random_index.hpp"
#include "core/tpg/program_analysis.hpp"

namespace tpgx::tpg {

namespace {

// ceil(log2(n)) for n >= 1, as computeLineSize's ceill(log2l(n)).
int bits_for(int n) {
  int bits = 0;
  while ((1LL << bits) < n) ++bits;
  return bits;
}

// A value uniform in [0, n) other than `current` (GEGELATI's forced change: draw in [0, n - 2],
// then step over the current value).
int pick_other(Rng& rng, int n, int current) {
  if (n < 2) return current;
  int value = uniform_below<int>(rng, n - 1);
  if (value >= current) ++value;
  return value;
}

// The sources (ours) an operand slot may take: every source, or only those feeding a double.
std::vector<std::uint8_t> candidate_sources(const GegelatiLineSpace& s, bool reads_double) {
  std::vector<std::uint8_t> out;
  for (int k = 0; k < s.nb_sources; ++k) {
    const std::uint8_t source = s.source_of_index(k);
    if (!reads_double || GegelatiLineSpace::feeds_double(source)) out.push_back(source);
  }
  return out;
}

// initRandomCorrectLineOperand's choice of a data source: uniform among the candidates, except
// `excluded` when the change is forced. Returns false when there is none (the line is kept).
bool draw_source(const GegelatiLineSpace& s, bool reads_double, int excluded, Rng& rng,
                 std::uint8_t& out) {
  std::vector<std::uint8_t> choices = candidate_sources(s, reads_double);
  if (excluded >= 0) std::erase(choices, static_cast<std::uint8_t>(excluded));
  if (choices.empty()) return false;
  out =
      choices[static_cast<std::size_t>(uniform_below<int>(rng, static_cast<int>(choices.size())))];
  return true;
}

bool reads_slot(const GegelatiLineSpace& s, const Line& line, int slot) {
  return slot < s.arity[line.instruction];
}
}  // namespace

std::uint8_t GegelatiLineSpace::source_of_index(int index) const {
  if (index == 0) return kRegisters;
  if (nb_constants > 0 && index == 1) return kConstants;
  return kObservation;
}

int GegelatiLineSpace::index_of_source(std::uint8_t source) const {
  if (source == kRegisters) return 0;
  if (source == kConstants) return 1;
  return nb_constants > 0 ? 2 : 1;
}

GegelatiLineSpace gegelati_line_space(const Agent& shape) {
  GegelatiLineSpace s;
  s.nb_instructions = static_cast<int>(shape.instruction_names.size());
  if (s.nb_instructions < 2)
    throw std::invalid_argument("GEGELATI needs at least 2 instructions in the set");
  s.nb_registers = shape.nb_registers;
  s.nb_constants = shape.nb_constants;
  s.observation_size = shape.observation_size;
  s.arity = instruction_arities(shape);
  s.nb_sources = 2 + (s.nb_constants > 0 ? 1 : 0);
  s.largest_address_space = std::max({s.nb_registers, s.nb_constants, s.observation_size});
  s.instruction_bits = bits_for(s.nb_registers);
  s.destination_bits = bits_for(s.nb_instructions);
  s.source_bits = bits_for(s.nb_sources);
  s.location_bits = bits_for(s.largest_address_space);
  return s;
}

Line gegelati_random_line(const GegelatiLineSpace& s, Rng& rng) {
  Line line;
  line.destination = static_cast<std::uint8_t>(uniform_below<int>(rng, s.nb_registers));
  line.instruction = static_cast<std::uint8_t>(uniform_below<int>(rng, s.nb_instructions));
  for (int k = 0; k < kMaxOperands; ++k) {
    Operand& o = line.operands[k];
    draw_source(s, reads_slot(s, line, k), -1, rng, o.source);
    o.location = static_cast<std::uint16_t>(uniform_below<int>(rng, s.largest_address_space));
  }
  return line;
}

double gegelati_random_constant(const ProgramMutationParams& p, Rng& rng) {
  const auto lo = static_cast<std::int64_t>(p.minConstValue);
  const auto hi = static_cast<std::int64_t>(p.maxConstValue);
  return static_cast<double>(
      lo + static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(hi - lo + 1))));
}

Program gegelati_random_program(const GegelatiLineSpace& s, const ProgramMutationParams& p,
                                Rng& rng) {
  Program prog;
  for (int i = 0; i < s.nb_constants; ++i)
    prog.constants.push_back(gegelati_random_constant(p, rng));
  const int n = 1 + uniform_below<int>(rng, p.maxProgramSize);
  prog.lines.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) prog.lines.push_back(gegelati_random_line(s, rng));
  return prog;
}

void gegelati_alter_line(Line& line, const GegelatiLineSpace& s, Rng& rng) {
  const int bit = uniform_below<int>(rng, s.total_bits());
  if (bit < s.instruction_bits) {
    line.instruction =
        static_cast<std::uint8_t>(pick_other(rng, s.nb_instructions, line.instruction));
    // Operands the new instruction reads must come from a source that can feed them; only the
    // source changes (the location stays: it is taken modulo the new source's size).
    for (int k = 0; k < s.arity[line.instruction]; ++k) {
      Operand& o = line.operands[k];
      if (!GegelatiLineSpace::feeds_double(o.source)) draw_source(s, true, o.source, rng, o.source);
    }
    return;
  }
  if (bit < s.instruction_bits + s.destination_bits) {
    line.destination = static_cast<std::uint8_t>(pick_other(rng, s.nb_registers, line.destination));
    return;
  }
  const int operand_bit = bit - s.instruction_bits - s.destination_bits;
  const int slot = operand_bit / (s.source_bits + s.location_bits);
  Operand& o = line.operands[slot];
  if (operand_bit % (s.source_bits + s.location_bits) < s.source_bits)
    draw_source(s, reads_slot(s, line, slot), o.source, rng, o.source);
  else
    o.location = static_cast<std::uint16_t>(pick_other(rng, s.largest_address_space, o.location));
}

bool gegelati_mutate_program_once(Program& prog, const GegelatiLineSpace& s,
                                  const ProgramMutationParams& p, Rng& rng) {
  auto& lines = prog.lines;
  bool any = false;
  if (lines.size() > 1 && rng.chance(p.pDelete)) {
    any = true;
    lines.erase(lines.begin() + uniform_below<int>(rng, static_cast<int>(lines.size())));
  }
  if (static_cast<int>(lines.size()) < p.maxProgramSize && rng.chance(p.pAdd)) {
    any = true;
    const int at = uniform_below<int>(rng, static_cast<int>(lines.size()) + 1);
    lines.insert(lines.begin() + at, gegelati_random_line(s, rng));
  }
  if (rng.chance(p.pMutate)) {
    any = true;
    if (!lines.empty())
      gegelati_alter_line(
          lines[static_cast<std::size_t>(uniform_below<int>(rng, static_cast<int>(lines.size())))],
          s, rng);
  }
  if (rng.chance(p.pSwap)) {
    any = true;
    if (lines.size() >= 2) {
      const int n = static_cast<int>(lines.size());
      const int i = uniform_below<int>(rng, n);
      const int j = pick_other(rng, n, i);
      std::swap(lines[static_cast<std::size_t>(i)], lines[static_cast<std::size_t>(j)]);
    }
  }
  if (s.nb_constants > 0 && rng.chance(p.pConstantMutation)) {
    any = true;
    prog.constants[static_cast<std::size_t>(uniform_below<int>(rng, s.nb_constants))] =
        gegelati_random_constant(p, rng);
  }
  return any;
}

bool gegelati_identical_behaviour(const Agent& shape, const Program& a, const Program& b) {
  const ProgramAnalysis ea = analyse_program(shape, a), eb = analyse_program(shape, b);
  const std::vector<int> arity = instruction_arities(shape);
  std::size_t i = 0, j = 0;
  auto skip_introns = [](const ProgramAnalysis& e, std::size_t& k) {
    while (k < e.effective.size() && !e.effective[k]) ++k;
  };
  skip_introns(ea, i);
  skip_introns(eb, j);
  while (i < a.lines.size() && j < b.lines.size()) {
    const Line& la = a.lines[i];
    const Line& lb = b.lines[j];
    if (!(la == lb)) return false;
    for (int k = 0; k < arity[la.instruction]; ++k) {
      if (la.operands[k].source != kConstants || a.constants.empty()) continue;
      const std::size_t at = la.operands[k].location % a.constants.size();
      if (a.constants[at] != b.constants[at]) return false;
    }
    ++i;
    ++j;
    skip_introns(ea, i);
    skip_introns(eb, j);
  }
  return (i < a.lines.size()) == (j < b.lines.size());
}

}  // namespace tpgx::tpg
