#pragma once
// Reading a stats document back (docs/trace-format.md, "Stats document"): what other commands
// take from it (dot's edge widths and colours) is the root and every edge's win count, checked
// against the agent they are drawn on.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/tpg/agent.hpp"

namespace tpgx::explain {

struct StatsEdgeWins {
  std::size_t root = 0;                          // the root the statistics are about
  std::vector<std::vector<std::uint64_t>> wins;  // [team][edge] of the agent
};

// Throws tpgx::ConfigError naming the file and the field: not a stats document, a version this
// build does not read, stats of another agent (hash), a root, team or edge the agent lacks.
StatsEdgeWins read_stats_edge_wins(const std::filesystem::path& path, const tpg::Agent& agent);
// The same from a parsed document; `origin` names it in errors.
StatsEdgeWins stats_edge_wins_from_json(const nlohmann::json& doc, const std::string& origin,
                                        const tpg::Agent& agent);

}  // namespace tpgx::explain
