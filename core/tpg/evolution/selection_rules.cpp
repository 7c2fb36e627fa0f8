#include "core/tpg/evolution/selection_rules.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace tpgx::tpg {

std::vector<std::uint32_t> teams_to_remove(const Population& pop, const TrainParams& params,
                                           const std::vector<std::uint32_t>& spared) {
  std::vector<std::uint32_t> roots = pop.root_teams();
  std::erase_if(roots, [&](std::uint32_t r) {
    return std::find(spared.begin(), spared.end(), r) != spared.end();
  });
  std::stable_sort(roots.begin(), roots.end(), [&](std::uint32_t a, std::uint32_t b) {
    return pop.teams[a].score() < pop.teams[b].score();
  });
  std::size_t count =
      static_cast<std::size_t>(std::floor(params.ratioDeletedRoots * params.tpg.nbRoots));
  // A spared root stays, so the default rules' last root may go then.
  if (params.evolution == EvolutionMode::kGegelati14 || !spared.empty())
    count = std::min(count, roots.size());
  else
    count = std::min(count, roots.empty() ? 0 : roots.size() - 1);
  roots.resize(count);
  return roots;
}

std::vector<std::uint32_t> niche_elites(
    const Population& pop, const std::vector<std::uint32_t>& roots,
    const std::vector<std::vector<std::uint32_t>>& action_counts) {
  std::map<int, std::uint32_t> best;  // niche -> root
  for (std::size_t i = 0; i < roots.size(); ++i) {
    const std::vector<std::uint32_t>& counts = action_counts[i];
    int first = -1, second = -1;
    for (int a = 0; a < static_cast<int>(counts.size()); ++a) {
      if (counts[a] == 0) continue;
      if (first < 0 || counts[a] > counts[first]) {
        second = first;
        first = a;
      } else if (second < 0 || counts[a] > counts[second]) {
        second = a;
      }
    }
    if (first < 0) continue;  // not evaluated this generation
    const auto [it, inserted] = best.try_emplace(second, roots[i]);
    if (!inserted && pop.teams[roots[i]].score() > pop.teams[it->second].score())
      it->second = roots[i];
  }
  std::vector<std::uint32_t> elites;
  for (const auto& [niche, root] : best) elites.push_back(root);
  std::sort(elites.begin(), elites.end());
  return elites;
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
