#pragma once
// Global beam importance over many decisions (docs/explain.md, "Global importance"): per beam,
// the mean |Shapley value| over every decision of the episodes (a decision that does not read the
// beam contributes its exact 0), how often the beam had the largest |Shapley value| of a decision
// (it "decided the winner": the beam whose recorded value moved the path margin most), how often
// it was a player at all, and samples (value, Shapley) for SHAP-style beeswarm pictures.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

#include "core/env/env_config.hpp"
#include "core/tpg/agent.hpp"
#include "core/util/seed_range.hpp"
#include "explain/attribution.hpp"
#include "explain/trace.hpp"

namespace tpgx::explain {

struct BeamImportance {
  std::uint64_t decisions = 0;               // every decision counted (path or not)
  std::uint64_t decisions_with_players = 0;  // decisions with at least one player
  std::vector<double> sum_abs_shapley;       // per beam
  std::vector<std::uint64_t> players;        // per beam: decisions where it was a player
  std::vector<std::uint64_t> top_beam;       // per beam: decisions where its |Shapley| was largest
  // Per beam, (observation value, Shapley value) of the decisions where it was a player, in
  // decision order, thinned deterministically to at most kImportanceSamples.
  std::vector<std::vector<std::pair<double, double>>> samples;

  explicit BeamImportance(std::size_t beams = 0);
  double mean_abs_shapley(std::size_t beam) const;
  // Adds one decision's attribution (beams not in it count as exact zeros).
  void add(const Attribution& attribution);
  // Keeps every k-th sample of a beam with more than kImportanceSamples (k = ceil(n / cap)).
  void thin_samples();
};

inline constexpr std::size_t kImportanceSamples = 600;

// Traces seeds.first..seeds.last from `root` and attributes every decision (explain_step's
// Shapley values, no thresholds). Deterministic. Throws as collect_stats.
BeamImportance collect_importance(const tpg::Agent& agent, const env::EnvConfig& config,
                                  SeedRange seeds, std::uint32_t root = 0);
// The same over the given explanations (a report's, already computed).
BeamImportance importance_of(std::size_t beams, const std::vector<StepExplanation>& explanations,
                             std::uint64_t decisions);

// The stats document's "importance" object (docs/trace-format.md).
nlohmann::ordered_json importance_json(const BeamImportance& importance);

}  // namespace tpgx::explain
