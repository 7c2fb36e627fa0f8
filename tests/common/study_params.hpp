#pragma once
// The study's parameters (examples/params/study_best.json) cut down to a test run of seconds:
// fewer roots, fewer and shorter episodes, a smaller archive; the caller changes anything else.
#include <string>

#include "core/tpg/evolution/params.hpp"

namespace tpgx::testing {

inline tpg::TrainParams small_study_params(int roots, int episodes, int max_actions, int archive) {
  tpg::TrainParams p =
      tpg::load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best.json");
  p.tpg.nbRoots = roots;
  p.nbIterationsPerPolicyEvaluation = episodes;
  p.maxNbActionsPerEval = max_actions;
  p.archiveSize = archive;
  return p;
}

}  // namespace tpgx::testing
