#pragma once
// Usage statistics of one root of an agent over a range of episodes (docs/explain.md): how often
// each team is visited, each edge wins, each program runs and each beam is read, the path-length
// and margin distributions, and the graph structure seen from the root.
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/env/env_config.hpp"
#include "core/tpg/agent.hpp"
#include "core/util/seed_range.hpp"
#include "explain/graph_structure.hpp"
#include "explain/importance.hpp"

namespace tpgx::explain {

// The distribution of a quantity that may be +inf (margins) but never NaN.
struct Distribution {
  std::uint64_t count = 0, zero_count = 0, infinite_count = 0;
  // Nearest-rank quantiles over every value (+inf included): min, 5%, 25%, 50%, 75%, 95%, max.
  std::array<double, 7> quantiles{};
  // Decade bins: [0] exactly 0, [1] (0, 1e-6], [2] (1e-6, 1e-5], ..., [12] (1e4, 1e5],
  // [13] (1e5, +inf) finite, [14] +inf.
  std::array<std::uint64_t, 15> histogram{};
};
inline constexpr std::array<double, 7> kQuantileLevels{0, 0.05, 0.25, 0.5, 0.75, 0.95, 1};
// Sorts `values` (no NaN) and summarises them.
Distribution summarise(std::vector<double> values);
// The text label of histogram bin `bin` ("0", "(0, 1e-06]", ..., "inf").
std::string histogram_bin_label(std::size_t bin);
// {"count", "zeros", "infinite", "quantiles", "histogram"} (docs/trace-format.md).
nlohmann::ordered_json distribution_to_json(const Distribution& d);

struct UsageStats {
  std::string agent_hash;
  env::EnvConfig config;
  SeedRange seeds;
  std::uint32_t root = 0;
  tpg::VertexRef root_vertex;
  std::uint64_t episodes = 0, decisions = 0;
  std::array<std::uint64_t, 4> outcomes{};  // indexed by Outcome

  std::vector<std::uint64_t> team_visits;         // per team
  std::vector<std::uint64_t> edge_wins;           // per edge, teams in order, edges in team order
  std::vector<std::uint32_t> edge_team;           // per edge: its team
  std::vector<std::uint32_t> edge_first;          // per team: its first edge's index
  std::vector<std::uint64_t> program_executions;  // per program (once per decision at most)
  // Per beam: executions of programs that read it, and wins of edges whose program reads it.
  std::vector<std::uint64_t> beam_reads_by_execution, beam_reads_by_win;
  std::vector<std::uint64_t> path_length_histogram;  // [k]: decisions visiting k vertices
  Distribution visit_margin;                         // the margin of every team visit
  Distribution decision_margin;  // per decision: the smallest margin along its path
  GraphStructure structure;
  // Global beam importance over the same decisions (collect_importance), when computed.
  std::optional<BeamImportance> importance;

  // Among reachable teams / their edges / their programs: the ones never used.
  std::vector<std::uint32_t> never_visited_teams() const;
  std::vector<std::uint32_t> never_winning_edges() const;  // edge indices (see edge_team)
  std::vector<std::uint32_t> never_executed_programs(const tpg::Agent& agent) const;
};

// Plays seeds.first..seeds.last from root index `root` and counts. Deterministic.
// Throws tpgx::ConfigError when the agent does not fit the environment or the root is unknown.
UsageStats collect_stats(const tpg::Agent& agent, const env::EnvConfig& config, SeedRange seeds,
                         std::uint32_t root = 0);

inline constexpr const char* kStatsFormatName = "tpg-explain-stats";
inline constexpr int kStatsFormatVersion = 1;
// The stats document (docs/trace-format.md, "Stats document").
nlohmann::ordered_json stats_to_json(const tpg::Agent& agent, const UsageStats& stats);

}  // namespace tpgx::explain
