#pragma once
// How an episode of any environment stands: still running, or how it ended. Shared by every
// environment (core/forest, core/corridor) so that traces, statistics and reports count the same
// outcomes whatever the task.
#include <cstdint>

namespace tpgx {

enum class Outcome : std::uint8_t { Running, Collision, Goal, Truncated };

// "running", "collision", "goal", "truncation" (the names in every JSON document).
constexpr const char* outcome_name(Outcome outcome) {
  switch (outcome) {
    case Outcome::Running:
      return "running";
    case Outcome::Collision:
      return "collision";
    case Outcome::Goal:
      return "goal";
    case Outcome::Truncated:
      return "truncation";
  }
  return "unknown";
}

}  // namespace tpgx
