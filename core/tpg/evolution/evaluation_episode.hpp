#pragma once
// One training episode of a root, and what it leaves for the archive: the trainer's evaluation
// job. Two ways to feed the archive, one per evolution rule set:
// - the default rules keep a reservoir sample of the episode's decisions (every bid of each), so
//   the archive samples the whole generation whatever its size;
// - GEGELATI 1.4.0 (TPGExecutionEngine::evaluateEdge with an Archive) records each program
//   execution, i.e. each edge of each visited team, with probability archivingProbability.
#include <cstdint>
#include <utility>
#include <vector>

#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/evolution/learning_environment.hpp"
#include "core/util/rng.hpp"

namespace tpgx::tpg {

struct EpisodeResult {
  double score = 0;
  std::uint64_t steps = 0;
  // Decisions kept for the archive: the observation and the (program index, raw bid) pairs kept
  // from it.
  std::vector<std::vector<double>> observations;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> bids;
  // How often the root chose each action (indexed by action id), counted only when the caller
  // sized it (nb_actions entries; empty: not counted).
  std::vector<std::uint32_t> action_counts;
  std::size_t record_count() const;
  void forget_records();  // frees them (their records cannot reach the archive any more)
};

// The episode from `forest_seed` (at most max_actions decisions), with a reservoir of `reservoir`
// decisions (slot chosen before each decision with `rng`; 0 keeps none).
void run_sampled_episode(const CompiledAgent& compiled, DecisionState& state,
                         LearningEnvironment& env, VertexRef root, std::uint64_t forest_seed,
                         int max_actions, std::size_t reservoir, Rng& rng, EpisodeResult& out);

// The episode, recording every edge evaluation with probability `probability` (the gaps between
// records are geometric: the same distribution as one trial per evaluation, one draw per
// record). A program shared by several evaluated edges is recorded once per edge, as GEGELATI
// executes it once per edge.
void run_recorded_episode(const CompiledAgent& compiled, DecisionState& state,
                          LearningEnvironment& env, VertexRef root, std::uint64_t forest_seed,
                          int max_actions, double probability, Rng& rng, EpisodeResult& out);

// Trials until the first success of Bernoulli(p) trials (>= 1; UINT64_MAX when p <= 0).
std::uint64_t geometric_gap(double p, Rng& rng);

}  // namespace tpgx::tpg
