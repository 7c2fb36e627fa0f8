#include "core/tpg/evolution/selection_rules.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace tpgx::tpg {

std::vector<std::uint32_t> teams_to_remove(const Population& pop, const TrainParams& params,
                                           const std::vector<std::uint32_t>& spared,
                                           const std::vector<double>* ranking) {
  std::vector<std::uint32_t> roots = pop.root_teams();
  std::erase_if(roots, [&](std::uint32_t r) {
    return std::find(spared.begin(), spared.end(), r) != spared.end();
  });
  const auto rank = [&](std::uint32_t t) { return ranking ? (*ranking)[t] : pop.teams[t].score(); };
  std::stable_sort(roots.begin(), roots.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return rank(a) < rank(b); });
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

std::vector<double> forest_shares(const std::vector<int>& forest, const std::vector<double>& score,
                                  int nb_forests, double exponent) {
  const auto n = static_cast<std::size_t>(nb_forests);
  std::vector<double> lo(n, std::numeric_limits<double>::infinity());
  std::vector<double> hi(n, -std::numeric_limits<double>::infinity());
  for (std::size_t j = 0; j < forest.size(); ++j) {
    const auto f = static_cast<std::size_t>(forest[j]);
    lo[f] = std::min(lo[f], score[j]);
    hi[f] = std::max(hi[f], score[j]);
  }
  std::vector<double> share(forest.size(), 0.0), total(n, 0.0);
  for (std::size_t j = 0; j < forest.size(); ++j) {
    const auto f = static_cast<std::size_t>(forest[j]);
    share[j] = hi[f] > lo[f] ? (score[j] - lo[f]) / (hi[f] - lo[f]) : 0.0;
    total[f] += share[j];
  }
  for (std::size_t j = 0; j < forest.size(); ++j) {
    const double t = total[static_cast<std::size_t>(forest[j])];
    share[j] = t > 0 ? share[j] / t : 0.0;
    // pow(x, 1) is x, but the default path stays free of it.
    if (exponent != 1.0) share[j] = std::pow(share[j], exponent);
  }
  return share;
}

}  // namespace tpgx::tpg
