#pragma once
// What if the agent had acted otherwise? For each step k of a traced episode, the episode is
// played again from step k with each of the environment's actions substituted at k (or held for
// `hold` steps) and the agent's own policy afterwards, to its end. Exact: the episode is a pure
// function of (config, seed, actions) and a TPG decision a pure function of the observation.
// From the outcomes: the point of no return of a collision, an importance per step, the most
// critical steps with their best alternative (docs/explain.md, "What if").
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/forest/env.hpp"
#include "core/tpg/agent.hpp"
#include "explain/trace.hpp"

namespace tpgx::explain {

struct WhatifOptions {
  std::uint32_t first_step = 0;  // range of substituted steps,
  std::uint32_t last_step = std::numeric_limits<std::uint32_t>::max();  // inclusive (clamped)
  std::uint32_t hold = 1;  // the alternative is taken for this many steps, then the policy
  int threads = 1;         // results are identical at any count
  // Exact shortcuts, each proven to change no result (tests compare with the plain run):
  // rollouts run the exact-pruned agent (docs/pruning.md: the same decision on every
  // observation); an alternative whose state after its hold equals the recorded state of that
  // step bit for bit (UAV position, velocity and step; the trees do not depend on the UAV) ends
  // as the recorded episode did, and so does a rollout that meets the recorded trajectory
  // later; alternatives of one step whose states after the hold are equal bit for bit share one
  // rollout. false: every alternative is played in full with the agent as given.
  bool shortcuts = true;
  std::size_t critical_count = 10;  // the most important steps listed
  // Called with (steps done, steps in all) as steps complete, from one thread at a time.
  std::function<void(std::size_t, std::size_t)> progress;
};

// Where one alternative ended.
struct AlternativeOutcome {
  forest::Outcome outcome = forest::Outcome::Running;
  std::uint32_t steps = 0;  // the episode's length at its end
  double final_y = 0;
  double tpg_score = 0;  // the study's score: -25 collision, +100 goal, else final y - goal y
  bool operator==(const AlternativeOutcome&) const = default;
};

struct StepWhatif {
  std::uint32_t step = 0;
  int agent_action = 0;                          // the recorded action
  std::vector<AlternativeOutcome> alternatives;  // per action id (the agent's own included)
  double importance = 0;                         // max - min of tpg_score over the alternatives
  double distance_spread = 0;  // max - min of final_y (m): how far the choice moves the end
  double best_score = 0;       // the max
  int best_action = 0;         // the best alternative (ties: larger final y, fewer steps, lower id)
  double regret = 0;           // best_score - the agent's action's score (>= 0)
  bool agent_among_best = false;  // the agent's action reaches best_score
  std::uint32_t goals = 0, collisions = 0, truncations = 0;  // alternatives ending so
  bool operator==(const StepWhatif&) const = default;
};

// For a collision: the last step from which some alternative avoids the collision and the
// first from which none does (docs/explain.md).
struct PointOfNoReturn {
  bool applies = false;       // the recorded episode ended in a collision
  bool found = false;         // `step` is known within the examined steps
  std::uint32_t step = 0;     // from this step on, no examined alternative avoids the collision
  bool at_or_before = false;  // no examined step was rescuable: the point is `step` or earlier
  bool last_step_rescuable = false;  // even the last decision could avoid it: no such point
  bool has_rescue = false;
  std::uint32_t last_rescue_step = 0;  // the last step with an alternative avoiding the collision
  int rescue_action = 0;               // its best alternative
  bool has_goal_rescue = false;
  std::uint32_t last_goal_step = 0;  // the last step with an alternative reaching the goal
};

struct RolloutCounts {
  std::uint64_t alternatives = 0;     // (step, action) pairs
  std::uint64_t rollouts = 0;         // alternatives actually played past their hold
  std::uint64_t simulated_steps = 0;  // environment steps simulated
  std::uint64_t rejoined = 0;         // rollouts ended on meeting the recorded trajectory
  std::uint64_t shared = 0;           // alternatives that reused another's rollout
};

struct WhatifResult {
  std::string agent_hash;
  std::uint64_t seed = 0;
  std::uint32_t root = 0;
  std::uint32_t hold = 1;
  bool shortcuts = true;
  std::uint32_t first_step = 0, last_step = 0;  // the examined steps, inclusive
  AlternativeOutcome recorded;                  // the traced episode's own end
  std::vector<StepWhatif> steps;                // first_step..last_step
  PointOfNoReturn point_of_no_return;
  std::vector<std::uint32_t> critical;  // indices into steps, most important first
  RolloutCounts counts;
};

// The agent must be the trace's (the caller checks the hash). Throws tpgx::ConfigError when the
// agent does not reproduce the trace, the range is empty or hold is 0.
WhatifResult whatif(const tpg::Agent& agent, const EpisodeTrace& trace,
                    const WhatifOptions& options);

// The order of critical steps: importance, then distance spread, then regret (larger first),
// then the earlier step.
std::vector<std::uint32_t> critical_steps(const std::vector<StepWhatif>& steps, std::size_t count);
PointOfNoReturn point_of_no_return(const AlternativeOutcome& recorded,
                                   const std::vector<StepWhatif>& steps,
                                   std::uint32_t last_trace_step);

inline constexpr const char* kWhatifFormatName = "tpg-explain-whatif";
inline constexpr int kWhatifFormatVersion = 1;
// The whatif document (docs/trace-format.md, "Whatif document").
nlohmann::ordered_json whatif_to_json(const EpisodeTrace& trace, const WhatifResult& result);

// What importance measures, in one sentence (reports print it).
extern const char* const kImportanceStatement;

}  // namespace tpgx::explain
