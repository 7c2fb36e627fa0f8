#pragma once
// The agent code is generated from: the user's agent as it is, or (with --prune exact) what the
// chosen roots reach after the exact tier of explain's prune. Either way the counts of what
// that tier removes are known, so codegen can say what pruning would save.
#include <cstdint>
#include <string>
#include <vector>

#include "core/tpg/agent.hpp"
#include "explain/prune.hpp"

namespace tpgx::codegen {

struct PreparedAgent {
  tpg::Agent agent;                  // generate from this one
  std::vector<std::uint32_t> roots;  // its root indices to emit, one per chosen root
  bool pruned = false;
  explain::AgentSize reached;         // what the chosen roots reach in the user's agent
  explain::AgentSize reached_pruned;  // the same after the exact tier of prune
};

// `roots` are indices into agent.roots. With `prune`, the result holds only what they reach,
// pruned, with exactly those roots in that order (root k of the result is roots[k]); without,
// it is `agent` itself. Throws tpgx::ConfigError for a root out of range.
PreparedAgent prepare_agent(const tpg::Agent& agent, const std::vector<std::uint32_t>& roots,
                            bool prune);

}  // namespace tpgx::codegen
