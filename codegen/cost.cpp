#include "codegen/cost.hpp"

#include <algorithm>
#include <limits>
#include <map>

namespace tpgx::codegen {

namespace {

std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b
             ? std::numeric_limits<std::uint64_t>::max()
             : a + b;
}

struct Graph {
  std::map<std::uint32_t, const TeamPlan*> plan;     // team -> its plan
  std::map<std::uint32_t, const CProgram*> program;  // program index -> its code
};

DecisionCost max_of(const DecisionCost& a, const DecisionCost& b) {
  return {std::max(a.teams, b.teams), std::max(a.programs, b.programs),
          std::max(a.arithmetic_lines, b.arithmetic_lines), std::max(a.libm_calls, b.libm_calls)};
}

// Depth-first over every path; `runs` counts how often each program is on the current path.
struct Enumerator {
  const Graph& g;
  std::map<std::uint32_t, int> runs;
  DecisionCost current, worst;

  void visit(tpg::VertexRef v) {
    if (!v.is_team()) {
      worst = max_of(worst, current);
      return;
    }
    const TeamPlan& plan = *g.plan.at(v.index);
    const DecisionCost saved = current;
    ++current.teams;
    for (std::uint32_t p : plan.programs)
      if (runs[p]++ == 0) {
        const CProgram& c = *g.program.at(p);
        ++current.programs;
        current.arithmetic_lines += c.operations - c.libm_calls;
        current.libm_calls += c.libm_calls;
      }
    for (tpg::VertexRef next : plan.next) visit(next);
    for (std::uint32_t p : plan.programs) --runs[p];
    current = saved;
  }
};

}  // namespace

WorstCase worst_case(const GeneratedLibrary& lib, std::uint64_t enumerate_limit) {
  Graph g;
  for (const TeamPlan& p : lib.plans) g.plan[p.team] = &p;
  for (const CProgram& p : lib.programs) g.program[p.program] = &p;

  // Paths and the longest-path bound, from the actions back to the roots (plans are sources
  // first, so walking them backwards meets every team after all teams it points to).
  std::map<std::uint32_t, std::uint64_t> paths;
  std::map<std::uint32_t, DecisionCost> bound;
  for (auto it = lib.plans.rbegin(); it != lib.plans.rend(); ++it) {
    std::uint64_t count = 0;
    DecisionCost below;
    for (tpg::VertexRef v : it->next) {
      count = saturating_add(count, v.is_team() ? paths.at(v.index) : 1);
      if (v.is_team()) below = max_of(below, bound.at(v.index));
    }
    DecisionCost own{1, 0, 0, 0};
    for (std::uint32_t p : it->programs) {
      const CProgram& c = *g.program.at(p);
      ++own.programs;
      own.arithmetic_lines += c.operations - c.libm_calls;
      own.libm_calls += c.libm_calls;
    }
    paths[it->team] = count;
    bound[it->team] = {below.teams + own.teams, below.programs + own.programs,
                       below.arithmetic_lines + own.arithmetic_lines,
                       below.libm_calls + own.libm_calls};
  }
  WorstCase w;
  for (tpg::VertexRef r : lib.root_vertices)
    w.paths = saturating_add(w.paths, r.is_team() ? paths.at(r.index) : 1);
  if (w.paths <= enumerate_limit) {
    Enumerator e{g, {}, {}, {}};
    for (tpg::VertexRef r : lib.root_vertices) e.visit(r);
    w.worst = e.worst;
    w.exact = true;
    return w;
  }
  for (tpg::VertexRef r : lib.root_vertices)
    if (r.is_team()) w.worst = max_of(w.worst, bound.at(r.index));
  return w;
}

}  // namespace tpgx::codegen
