#pragma once
// Crossover, for the tpg-explain params keys pTeamCrossover and pProgramCrossover
// (docs/training.md). A child team may hold the edges of two parents, and a mutated program may
// start from the head of its own lines and the tail of another program's, so that what two
// lineages found separately can meet in one root.
#include <cstdint>

#include "core/tpg/agent.hpp"
#include "core/util/rng.hpp"

namespace tpgx::tpg {

// Appends to `child` each edge of `other` that it does not hold yet (same program and
// destination), in `other`'s order, then removes edges drawn uniformly (from either parent)
// until at most `max_edges` remain.
void cross_teams(Team& child, const Team& other, int max_edges, Rng& rng);

// One-point crossover: the first k lines of `first` (k uniform in 0..size), then the lines of
// `second` from j on (j uniform in 0..size), cut at `max_lines`. `first`'s constants are kept.
// Never empty when `first` is not: an empty splice keeps `first`'s first line.
Program cross_programs(const Program& first, const Program& second, int max_lines, Rng& rng);

}  // namespace tpgx::tpg
