#include "core/tpg/evolution/crossover.hpp"

#include <algorithm>

#include "core/tpg/evolution/random_index.hpp"

namespace tpgx::tpg {

void cross_teams(Team& child, const Team& other, int max_edges, Rng& rng) {
  for (const Edge& e : other.edges)
    if (std::find(child.edges.begin(), child.edges.end(), e) == child.edges.end())
      child.edges.push_back(e);
  while (child.edges.size() > static_cast<std::size_t>(max_edges))
    child.edges.erase(child.edges.begin() + uniform_below<long>(rng, child.edges.size()));
}

Program cross_programs(const Program& first, const Program& second, int max_lines, Rng& rng) {
  Program out = first;
  const std::size_t keep = uniform_below<std::size_t>(rng, first.lines.size() + 1);
  const std::size_t from = uniform_below<std::size_t>(rng, second.lines.size() + 1);
  out.lines.resize(keep);
  out.lines.insert(out.lines.end(), second.lines.begin() + static_cast<long>(from),
                   second.lines.end());
  if (out.lines.size() > static_cast<std::size_t>(max_lines))
    out.lines.resize(static_cast<std::size_t>(max_lines));
  if (out.lines.empty() && !first.lines.empty()) out.lines.push_back(first.lines.front());
  return out;
}

}  // namespace tpgx::tpg
