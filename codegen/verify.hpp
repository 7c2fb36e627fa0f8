#pragma once
// Proof by replay: the generated library, compiled with a host C compiler, against the engine on
// the same observations (a user's CSV, or the observations of traced episodes): the same action
// from every root, and the same path of vertices when the library records paths.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "codegen/c_library.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/util/csv.hpp"
#include "core/util/seed_range.hpp"

namespace tpgx::codegen {

// The engine's decision, its path written as the generated code writes it (team t as t, action
// vertex a as agent_teams + a).
struct PathDecision {
  int action = -1;
  std::vector<int> path;
};
PathDecision engine_path_decision(const tpg::CompiledAgent& agent, tpg::DecisionState& state,
                                  tpg::VertexRef root, const double* observation);

// One line of PREFIX_replay's output.
struct ReplayRow {
  std::uint32_t root = 0, observation = 0;
  int action = -1;
  std::vector<int> path;  // empty when the library has no path variant
};
// Parses the replay tool's output; `agent_teams` turns A<a> back into ids.
std::vector<ReplayRow> parse_replay_output(const std::string& text, std::uint32_t agent_teams);

struct Verification {
  std::string compiler;  // the host compiler's version line
  std::size_t roots = 0, decisions = 0;
  std::size_t action_differences = 0, path_differences = 0;
  bool paths_compared = false;
  std::string first_difference;  // empty when everything agreed
  bool identical() const { return action_differences == 0 && path_differences == 0; }
};

// Compiles `library` with host compiler `cc` and replays, for every emitted root k, the rows of
// observations(k). Actions are compared with the engine on `reference` (the agent the user
// gave) from its root reference_roots[k], paths with the engine on `generated_from` (the agent
// the code was generated from: the same, or its pruned form) from the library's root k. Throws
// std::runtime_error when the code does not compile or run.
Verification verify_library(const GeneratedLibrary& library, const tpg::Agent& reference,
                            const std::vector<std::uint32_t>& reference_roots,
                            const tpg::Agent& generated_from,
                            const std::function<ObservationTable(std::size_t root)>& observations,
                            const std::string& cc);

// The observations of `reference`'s traced episodes `seeds` from agent root `root` (explain's
// traces), as a table.
ObservationTable episode_observations(const tpg::Agent& reference,
                                      const forest::ForestConfig& config, SeedRange seeds,
                                      std::uint32_t root);

}  // namespace tpgx::codegen
