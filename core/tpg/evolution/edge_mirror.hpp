#pragma once
// The mirror of an environment (left <-> right), for the tpg-explain params key pMirrorEdge: an
// edge added to a child may be the mirror of one of its own edges, a copy of its program that
// reads the mirrored inputs, sent to the mirrored action. A team that dodges one way then gets
// the means to dodge the other way when the scene is mirrored (docs/training.md).
#include <cstdint>
#include <vector>

#include "core/tpg/agent.hpp"

namespace tpgx::tpg {

// Two involutions: input[i] is the observation index that plays input i's part in the mirrored
// scene, action[a] the environment action id that mirrors action id a.
struct EdgeMirror {
  std::vector<std::uint32_t> input;
  std::vector<std::uint32_t> action;
};

// `program` with every observation operand's location (taken modulo observation_size, as at
// execution) replaced by its mirror; registers and constants are unchanged.
Program mirrored_program(const Program& program, const EdgeMirror& mirror);

}  // namespace tpgx::tpg
