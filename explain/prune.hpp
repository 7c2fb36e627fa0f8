#pragma once
// Pruning in tiers of proof (docs/pruning.md):
//  exact     for every observation in [0, 1]^n: unreachable teams and programs, intron lines,
//            edges interval arithmetic proves can never win, one-edge teams collapsed into
//            their parents' edges;
//  verified  also edges that never won on corpus episodes, accepted only when a side-by-side
//            replay of separate verification episodes gives the same action at every step.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/env/env_config.hpp"
#include "core/tpg/agent.hpp"
#include "explain/stats.hpp"

namespace tpgx::explain {

struct AgentSize {
  std::size_t teams = 0, edges = 0, programs = 0, lines = 0, effective_lines = 0, beams_read = 0;
};
AgentSize measure(const tpg::Agent& agent);

struct TierReport {
  std::string tier;
  std::size_t removed_teams = 0, removed_edges = 0, removed_programs = 0, removed_lines = 0;
  std::size_t collapsed_teams = 0;
  std::vector<std::uint16_t> beams_no_longer_read;
  AgentSize after;
};

struct Divergence {
  std::uint64_t seed = 0;
  std::uint32_t step = 0;
  int original_action = 0, pruned_action = 0;
  std::uint32_t team = 0;  // first team of the original path whose winner differs
  std::vector<double> original_bids, pruned_bids;  // that team's raw bids in both agents
};

struct Verification {
  SeedRange seeds;
  std::uint64_t episodes = 0, steps = 0;
  std::optional<Divergence> divergence;  // empty: identical at every step
};

struct PruneResult {
  tpg::Agent agent;
  AgentSize before;
  std::vector<TierReport> tiers;
  std::optional<Verification> verification;
};

// Tier exact only.
PruneResult prune_exact(const tpg::Agent& agent);
// Tier exact, then never-winning edges of root `root` on the corpus, then verification.
PruneResult prune_verified(const tpg::Agent& agent, const env::EnvConfig& config, SeedRange corpus,
                           SeedRange verify, std::uint32_t root = 0);
// Replays `verify` with both agents side by side (the original drives the episode).
Verification verify_same_decisions(const tpg::Agent& original, std::uint32_t original_root,
                                   const tpg::Agent& pruned, std::uint32_t pruned_root,
                                   const env::EnvConfig& config, SeedRange verify);

nlohmann::ordered_json prune_report_json(const PruneResult& result, const std::string& source_hash);
std::string prune_report_text(const PruneResult& result);

// Edges (team, edge index) that interval arithmetic proves can never win for any observation in
// [0, 1]^n: a later sibling whose ranked bid is always >= theirs, or an earlier one whose ranked
// bid is always > theirs (ties go to the last edge). What exact pruning removes first.
std::vector<std::pair<std::uint32_t, std::uint32_t>> interval_losers(const tpg::Agent& agent);

// Pieces, for tests: removing edges by (team, edge index) then what becomes unreachable.
tpg::Agent remove_edges(const tpg::Agent& agent,
                        const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges);

}  // namespace tpgx::explain
