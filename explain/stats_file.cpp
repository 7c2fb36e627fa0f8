#include "explain/stats_file.hpp"

#include "core/tpg/agent_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"
#include "explain/stats.hpp"

namespace tpgx::explain {

StatsEdgeWins stats_edge_wins_from_json(const nlohmann::json& doc, const std::string& origin,
                                        const tpg::Agent& agent) {
  const JsonReader in(doc, origin);
  if (in["format"].string() != kStatsFormatName)
    in["format"].fail(std::string("not a ") + kStatsFormatName + " document");
  in["version"].integer(kStatsFormatVersion, kStatsFormatVersion);
  const std::string hash = in["agent_hash"].string();
  if (hash != tpg::agent_hash(agent))
    in["agent_hash"].fail("the stats were collected with another agent (hash " + hash + ")");
  StatsEdgeWins out;
  out.root = static_cast<std::size_t>(
      in["root"].integer(0, static_cast<std::int64_t>(agent.roots.size()) - 1));
  for (const auto& team : agent.teams) out.wins.emplace_back(team.edges.size(), 0);
  const JsonReader edges = in["edges"];
  const std::size_t n = edges.array_size();
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader e = edges.at(i);
    const auto team = static_cast<std::size_t>(
        e["team"].integer(0, static_cast<std::int64_t>(agent.teams.size()) - 1));
    const auto edge = static_cast<std::size_t>(
        e["edge"].integer(0, static_cast<std::int64_t>(agent.teams[team].edges.size()) - 1));
    out.wins[team][edge] = e["wins"].uint64();
  }
  return out;
}

StatsEdgeWins read_stats_edge_wins(const std::filesystem::path& path, const tpg::Agent& agent) {
  return stats_edge_wins_from_json(load_json_file(path), path.string(), agent);
}

}  // namespace tpgx::explain
