#include "codegen/prepare.hpp"

#include "core/util/json_config.hpp"

namespace tpgx::codegen {

PreparedAgent prepare_agent(const tpg::Agent& agent, const std::vector<std::uint32_t>& roots,
                            bool prune) {
  std::vector<tpg::VertexRef> vertices;
  for (std::uint32_t r : roots) {
    if (r >= agent.roots.size())
      throw ConfigError("--root: " + std::to_string(r) + " does not exist (the agent has " +
                        std::to_string(agent.roots.size()) + " roots)");
    vertices.push_back(agent.roots[r]);
  }
  const tpg::Agent reach = tpg::extract_reachable(agent, vertices);
  explain::PruneResult pruned = explain::prune_exact(reach);
  // The exact tier never removes a root (a team always keeps an edge that can win), so root k
  // of the pruned agent is still roots[k]; check it rather than trust it.
  if (pruned.agent.roots.size() != roots.size())
    throw std::logic_error("prune removed a root; codegen cannot number the roots");
  PreparedAgent out;
  out.reached = explain::measure(reach);
  out.reached_pruned = explain::measure(pruned.agent);
  out.pruned = prune;
  if (prune) {
    out.agent = std::move(pruned.agent);
    for (std::uint32_t k = 0; k < roots.size(); ++k) out.roots.push_back(k);
  } else {
    out.agent = agent;
    out.roots = roots;
  }
  return out;
}

}  // namespace tpgx::codegen
