#pragma once
// One episode of an agent in any environment of the seam (core/env), with a recorder watching it.
// The same loop (and the same templated tpg::decide) serves untraced runs, traces and statistics,
// so a traced decision is exactly the untraced one: only the recorder's hooks differ.
#include <cstdint>
#include <limits>
#include <string>

#include "core/env/env_config.hpp"
#include "core/env/episode.hpp"
#include "core/tpg/agent.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"

namespace tpgx::explain {

// A recorder is a tpg decision observer with two more hooks around each step.
struct NullRecorder : tpg::NullObserver {
  template <class Env>
  void before_decision(const Env& /*env*/) {}
  template <class Env>
  void after_step(const Env& /*env*/, const tpg::Decision& /*decision*/) {}
};

// Runs the episode of `seed` from `root` to its end (collision, goal or truncation). `Env` is a
// final episode type (env::with_episode), so the loop calls the simulator directly.
template <class Env, class Recorder>
Outcome play_episode(const tpg::CompiledAgent& agent, tpg::DecisionState& state, Env& env,
                     std::uint64_t seed, tpg::VertexRef root, Recorder& recorder) {
  env.reset(seed);
  while (!env.done()) {
    recorder.before_decision(env);
    const tpg::Decision decision = tpg::decide(agent, state, root, env.observation(), recorder);
    env.step(decision.action_id);
    recorder.after_step(env, decision);
  }
  return env.outcome();
}

// The root vertex of root index `root` (an index into agent.roots). Throws tpgx::ConfigError
// naming the index and the number of roots when it is out of range.
tpg::VertexRef root_vertex(const tpg::Agent& agent, std::uint32_t root);

// Checks that the agent can act in the environment: as many inputs as the environment's beams
// and every action id in [0, nb_actions). Throws tpgx::ConfigError saying what does not fit.
void check_agent_fits(const tpg::Agent& agent, const env::EnvConfig& config);

// The label of action vertex `vertex`: the agent's own label, else the environment's.
std::string action_vertex_label(const tpg::Agent& agent, const env::EnvConfig& config,
                                std::uint32_t vertex);

// "T3" for team 3, "A5" for action vertex 5 (the notation of traces and reports).
std::string vertex_name(tpg::VertexRef vertex);
// The destination of a compiled edge as a vertex.
inline tpg::VertexRef edge_destination(const tpg::CompiledAgent& agent, std::uint32_t edge) {
  const std::uint32_t dest = agent.edges[edge].destination;
  return (dest & tpg::kActionBit) ? tpg::VertexRef{tpg::VertexRef::kAction, dest & ~tpg::kActionBit}
                                  : tpg::VertexRef{tpg::VertexRef::kTeam, dest};
}

// The margin of a decision between two ranked bids: winner - runner_up, and 0 when they are
// equal (a tie, +inf against +inf, -inf against -inf), so that it is never NaN.
inline double margin_between(double winner_ranked, double runner_up_ranked) {
  return winner_ranked == runner_up_ranked ? 0.0 : winner_ranked - runner_up_ranked;
}

// The highest and second-highest ranked bids of one team's edges, fed in edge order; the margin
// is +inf for a team with a single edge.
struct TopTwoBids {
  double best = -std::numeric_limits<double>::infinity();
  double second = -std::numeric_limits<double>::infinity();
  std::uint32_t count = 0;
  void add(double ranked) {
    if (ranked >= best) {
      second = best;
      best = ranked;
    } else if (ranked > second) {
      second = ranked;
    }
    ++count;
  }
  double margin() const {
    return count < 2 ? std::numeric_limits<double>::infinity() : margin_between(best, second);
  }
};

}  // namespace tpgx::explain
