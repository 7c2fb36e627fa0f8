#pragma once
// Steps 3 and 4 of a generation as pure functions of the population: which root teams the
// removal step takes out, and which root may replace the kept best one. Both rule sets live here
// (docs/training.md): the default, and GEGELATI 1.4.0's (learningAgent.cpp: decimateWorstRoots,
// updateEvaluationRecords) for evolution "gegelati-1.4".
#include <cstdint>
#include <optional>
#include <vector>

#include "core/tpg/evolution/params.hpp"
#include "core/tpg/evolution/population.hpp"

namespace tpgx::tpg {

// The floor(ratioDeletedRoots * nbRoots) root teams with the lowest scores, ties in root order
// (oldest first); action vertices are never removed nor counted. The default rules keep at least
// one root team; GEGELATI's may remove them all (its next populate then re-creates the graph).
// Roots in `spared` are never taken: the count comes from the other roots (all of them, and no
// more, when they are fewer).
// With `ranking` (one value per team of the graph), roots are ranked by it instead of their mean
// training score (fitnessSharing).
std::vector<std::uint32_t> teams_to_remove(const Population& pop, const TrainParams& params,
                                           const std::vector<std::uint32_t>& spared = {},
                                           const std::vector<double>* ranking = nullptr);

// fitnessSharing: each episode's share of its forest. An episode's outcome is its score scaled
// to [0, 1] by the lowest and highest score of the generation's episodes on the same forest (0
// for all of them when they are equal); its share is its outcome over the sum of the outcomes on
// that forest. A forest that many roots fly well is worth little to each of them, one that few
// fly well is worth much to those few (Kelly and Heywood's TPG). `forest[j]` in [0, nb_forests)
// is episode j's forest. Each share is then raised to `exponent` (fitnessSharingExponent; Kelly
// and Heywood cube it, which favours the few roots that own a forest over many that share it).
std::vector<double> forest_shares(const std::vector<int>& forest, const std::vector<double>& score,
                                  int nb_forests, double exponent = 1.0);

// actionProfileNiches: a root's niche is the action it chose second most often this generation
// (ties to the lower action id; -1 when it chose one action only): for a root that mostly flies
// forward, how it dodges. A pair of the two most used actions was tried first: with 40 actions
// nearly every root had a niche of its own, so nothing was selected. Given each evaluated
// root's action counts, returns the best-scoring root of every niche (ties: the first in
// `roots` order), sorted by team index.
std::vector<std::uint32_t> niche_elites(
    const Population& pop, const std::vector<std::uint32_t>& roots,
    const std::vector<std::vector<std::uint32_t>>& action_counts);

// The evaluated root with the highest score. Default rules: root teams only, the first of equal
// scores. GEGELATI: actions without incoming edge too, and the last of equal scores in its root
// order (actions, then teams oldest first). nullopt when no root has been evaluated.
std::optional<VertexRef> best_root_candidate(const Population& pop, EvolutionMode mode);

// Both rule sets keep the best root until it is gone or the candidate scores strictly higher.
bool replaces_kept_root(const Population& pop, std::optional<VertexRef> kept, VertexRef candidate);

}  // namespace tpgx::tpg
