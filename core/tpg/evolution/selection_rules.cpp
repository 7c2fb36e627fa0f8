#include "core/tpg/evolution/selection_rules.hpp"

#include <algorithm>
#include <cmath>

namespace tpgx::tpg {

std::vector<std::uint32_t> teams_to_remove(const Population& pop, const TrainParams& params) {
  std::vector<std::uint32_t> roots = pop.root_teams();
  std::stable_sort(roots.begin(), roots.end(), [&](std::uint32_t a, std::uint32_t b) {
    return pop.teams[a].score() < pop.teams[b].score();
  });
  std::size_t count =
      static_cast<std::size_t>(std::floor(params.ratioDeletedRoots * params.tpg.nbRoots));
  if (params.evolution == EvolutionMode::kGegelati14)
    count = std::min(count, roots.size());
  else
    count = std::min(count, roots.empty() ? 0 : roots.size() - 1);
  roots.resize(count);
  return roots;
}

std::optional<VertexRef> best_root_candidate(const Population& pop, EvolutionMode mode) {
  const bool gegelati = mode == EvolutionMode::kGegelati14;
  std::optional<VertexRef> candidate;
  double best = 0;
  auto consider = [&](VertexRef v) {
    const TeamRecord& rec = pop.record_of(v);
    if (rec.evaluations == 0) return;
    // GEGELATI's result map keeps equal keys in insertion order and takes its last element.
    if (!candidate || rec.score() > best || (gegelati && rec.score() == best)) {
      candidate = v;
      best = rec.score();
    }
  };
  if (gegelati)
    for (std::uint32_t a : pop.root_actions()) consider({VertexRef::kAction, a});
  for (std::uint32_t t : pop.root_teams()) consider({VertexRef::kTeam, t});
  return candidate;
}

bool replaces_kept_root(const Population& pop, std::optional<VertexRef> kept, VertexRef candidate) {
  return !kept || pop.record_of(candidate).score() > pop.record_of(*kept).score();
}

}  // namespace tpgx::tpg
