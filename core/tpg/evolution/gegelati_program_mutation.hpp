#pragma once
// Random lines, random programs and program mutation as GEGELATI 1.4.0 draws them (evolution
// "gegelati-1.4"; docs/training.md has the rule-by-rule comparison with the default operators in
// program_mutation.hpp). What differs from ours: operand sources are drawn among those that can
// feed the operand (a double: registers or the observation, never the integer constants),
// locations in GEGELATI's largest address space (taken modulo the source's size at execution),
// an altered line changes one field picked in proportion to its bits in GEGELATI's line encoding
// and always to a new value, constants are integers, and a swap exchanges two distinct lines.
#include <cstdint>
#include <vector>

#include "core/tpg/agent.hpp"
#include "core/tpg/evolution/params.hpp"
#include "core/util/rng.hpp"

namespace tpgx::tpg {

// The quantities GEGELATI's Environment derives from the program shape (environment.cpp).
struct GegelatiLineSpace {
  int nb_instructions = 11;
  int nb_registers = 16;
  int nb_constants = 5;
  int observation_size = 72;
  std::vector<int> arity;          // per instruction index
  int nb_sources = 3;              // registers, constants (only when there are any), observation
  int largest_address_space = 72;  // max(registers, constants, observation size)
  // LineSize (computeLineSize): GEGELATI sizes the instruction field from the register count and
  // the destination field from the instruction count (the names are swapped there; equal, 4 and
  // 4, with the study's 16 registers and 11 instructions).
  int instruction_bits = 4, destination_bits = 4, source_bits = 2, location_bits = 7;
  int total_bits() const {
    return instruction_bits + destination_bits + kMaxOperands * (source_bits + location_bits);
  }
  // GEGELATI numbers the sources 0 = registers, 1 = constants when there are any, then the data
  // sources; ours are fixed (Source). These map one numbering to the other.
  std::uint8_t source_of_index(int index) const;
  int index_of_source(std::uint8_t source) const;
  // Whether a source can feed a double operand: GEGELATI's constant handler only provides
  // Data::Constant, which no instruction of the study's set takes.
  static bool feeds_double(std::uint8_t source) { return source != kConstants; }
};

// Throws std::invalid_argument when the agent's instruction set has fewer than 2 instructions
// (GEGELATI refuses such an environment).
GegelatiLineSpace gegelati_line_space(const Agent& shape);

// initRandomCorrectLine: destination and instruction uniform; each operand slot the instruction
// reads gets a source uniform among those that feed a double, an unused slot one uniform among
// all sources; every location uniform in [0, largest_address_space).
Line gegelati_random_line(const GegelatiLineSpace& space, Rng& rng);
// An integer uniform in [minConstValue, maxConstValue] (getInt32), stored as a double.
double gegelati_random_constant(const ProgramMutationParams& params, Rng& rng);
// initRandomProgram: integer constants, then 1..maxProgramSize random lines.
Program gegelati_random_program(const GegelatiLineSpace& space, const ProgramMutationParams& params,
                                Rng& rng);
// alterCorrectLine: one bit of the line's encoding picked uniformly selects the field; the field
// gets a value different from its current one (a new instruction re-draws the sources its
// operands cannot read).
void gegelati_alter_line(Line& line, const GegelatiLineSpace& space, Rng& rng);
// mutateProgram: one trial of each operator (delete, add, alter, swap, constant). Returns
// whether any trial fired; a fired swap of a one-line program or a constant re-drawn to its old
// value still counts, as in GEGELATI.
bool gegelati_mutate_program_once(Program& program, const GegelatiLineSpace& space,
                                  const ProgramMutationParams& params, Rng& rng);
// Program::hasIdenticalBehavior: the same effective lines in the same order (and the same values
// of the constants they read).
bool gegelati_identical_behaviour(const Agent& shape, const Program& a, const Program& b);

}  // namespace tpgx::tpg
