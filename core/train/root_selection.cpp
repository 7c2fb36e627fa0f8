#include "core/train/root_selection.hpp"

#include <algorithm>
#include <stdexcept>
#include <tuple>

#include "core/train/forest_task.hpp"

namespace tpgx::train {

RootSelection select_root(const tpg::Population& population, const forest::ForestConfig& config,
                          std::uint64_t first, std::uint64_t last, int threads,
                          const SelectionProgress& progress) {
  std::vector<std::uint32_t> roots;
  for (std::uint32_t team : population.root_teams())
    if (population.teams[team].evaluations > 0) roots.push_back(team);
  RootSelection out;
  for (std::uint32_t team : roots) {
    const tpg::TeamRecord& rec = population.teams[team];
    const tpg::Agent policy = tpg::extract_policy(population.graph, {tpg::VertexRef::kTeam, team});
    const EvalSummary s = evaluate(config, first, last, agent_policy(policy), threads);
    out.ranking.push_back(
        {team, rec.uid, rec.score(), rec.evaluations, s.accuracy, s.mean_final_y});
    if (progress) progress(out.ranking.size(), roots.size());
  }
  if (out.ranking.empty()) throw std::invalid_argument("the population has no evaluated root");
  std::stable_sort(out.ranking.begin(), out.ranking.end(),
                   [](const RootCandidate& a, const RootCandidate& b) {
                     return std::tie(b.accuracy, b.mean_final_y, b.training_score) <
                            std::tie(a.accuracy, a.mean_final_y, a.training_score);
                   });
  out.best =
      tpg::extract_policy(population.graph, {tpg::VertexRef::kTeam, out.ranking.front().team});
  return out;
}

}  // namespace tpgx::train
