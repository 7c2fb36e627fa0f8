#pragma once
// The structure of an agent's graph as seen from one root, computed with Boost.Graph: which
// teams the root can reach (breadth_first_search), which teams every decision passes through
// (lengauer_tarjan_dominator_tree), and how deep each team lies (topological_sort).
#include <cstdint>
#include <vector>

#include "core/tpg/agent.hpp"

namespace tpgx::explain {

inline constexpr int kUnreachable = -1;

struct GraphStructure {
  std::vector<char> reachable;           // per team: the root can reach it
  std::vector<int> depth;                // per team: team hops on the longest path from the root
                                         // (0 for the root), kUnreachable when unreachable
  std::vector<int> immediate_dominator;  // per team: its immediate dominator team, kUnreachable
                                         // for the root and for unreachable teams
  std::vector<std::uint32_t> unreachable_teams;  // ascending
  // Teams on every path from the root to an action (so every decision visits them), from the
  // root down. Empty when the root is an action.
  std::vector<std::uint32_t> dominator_teams;
  int max_team_depth = 0;  // teams on the longest path (0 when the root is an action)
};

GraphStructure analyse_structure(const tpg::Agent& agent, tpg::VertexRef root);

}  // namespace tpgx::explain
