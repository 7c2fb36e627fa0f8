#pragma once
// Trace comparison: the first field where two traces differ (what `trace --verify` reports).
#include <optional>
#include <string>

#include "explain/trace.hpp"

namespace tpgx::explain {

struct TraceDifference {
  long step = -1;                // -1: a header field (agent hash, env, seed, root, outcome, ...)
  std::string field;             // e.g. "path[0].edges[2].raw_bid"
  std::string recorded;          // the value in the first trace
  std::string replayed;          // the value in the second
  std::string describe() const;  // "step 12, field path[0].winner: recorded 1, replayed 2"
};

// The first difference between a recorded trace `a` and its replay `b`. Doubles compare bit for
// bit, except that every NaN equals every NaN (payloads are not kept).
std::optional<TraceDifference> first_difference(const EpisodeTrace& a, const EpisodeTrace& b);

}  // namespace tpgx::explain
