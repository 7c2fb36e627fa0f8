#pragma once
// Choosing a run's agent on held-out forests: every root team of a population (a checkpoint's,
// typically the end of a run) is evaluated on the same forests, and the best one's policy is
// extracted. The trainer keeps the root with the best training (or in-run validation) score;
// this looks at the whole final population instead, on forests the run never saw.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/forest/config.hpp"
#include "core/tpg/agent.hpp"
#include "core/tpg/evolution/population.hpp"

namespace tpgx::train {

struct RootCandidate {
  std::uint32_t team = 0;  // index in the population
  std::uint64_t uid = 0;
  double training_score = 0;
  int evaluations = 0;
  double accuracy = 0;      // on the selection forests
  double mean_final_y = 0;  // metres
};

struct RootSelection {
  // Every evaluated root, best first: accuracy, then distance, then training score, then the
  // lower team index.
  std::vector<RootCandidate> ranking;
  tpg::Agent best;  // the first one's policy (extract_policy), provenance left empty
};

// Called after each root is evaluated: (roots done, roots in all).
using SelectionProgress = std::function<void(std::size_t, std::size_t)>;

// Evaluates every root team with at least one training evaluation on forest seeds first..last.
// Throws std::invalid_argument when the population has no evaluated root.
RootSelection select_root(const tpg::Population& population, const forest::ForestConfig& config,
                          std::uint64_t first, std::uint64_t last, int threads,
                          const SelectionProgress& progress = {});

}  // namespace tpgx::train
