#pragma once
// Random programs and program mutation (GEGELATI's operators: delete, add, alter, swap lines,
// re-draw a constant), over the agent's instruction set and operand sources.
#include "core/tpg/agent.hpp"
#include "core/tpg/evolution/params.hpp"
#include "core/util/rng.hpp"

namespace tpgx::tpg {

// The shape every generated line must fit.
struct ProgramShape {
  int nb_instructions = 11;
  int nb_registers = 16;
  int nb_constants = 5;
  int observation_size = 72;
};

Line random_line(const ProgramShape& shape, Rng& rng);
// 1..maxProgramSize random lines and random constants in [minConstValue, maxConstValue].
Program random_program(const ProgramShape& shape, const ProgramMutationParams& params, Rng& rng);
// Applies independent trials of each operator until at least one changed the program.
void mutate_program(Program& program, const ProgramShape& shape,
                    const ProgramMutationParams& params, Rng& rng);

}  // namespace tpgx::tpg
