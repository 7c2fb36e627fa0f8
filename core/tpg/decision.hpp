#pragma once
// Decisions: start at a root, run every outgoing program of the current team, follow the highest
// bid (NaN counts as -inf, ties go to the last edge), stop at an action. DecisionState is the
// per-thread mutable side: the memory block and a per-decision bid cache, so a program shared
// by several edges runs once per decision.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/interpreter.hpp"

namespace tpgx::tpg {

class DecisionState {
 public:
  explicit DecisionState(const CompiledAgent& agent)
      : memory_(make_memory(agent)),
        bid_(agent.programs.size(), 0.0),
        stamp_(agent.programs.size(), 0) {}

  // Starts a new decision on `observation` (read in place, so it must outlive the decision):
  // forgets cached bids (by advancing the stamp).
  void begin_decision(const double* observation) {
    observation_ = observation;
    if (++now_ == 0) {
      std::fill(stamp_.begin(), stamp_.end(), 0);
      now_ = 1;
    }
  }
  // The raw bid of `program` in this decision, running it only once.
  template <class Observer>
  double bid(const CompiledAgent& agent, std::uint32_t program, Observer& observer) {
    if (stamp_[program] == now_) return bid_[program];
    stamp_[program] = now_;
    const double raw = run_program(agent, agent.programs[program], memory_.data(), observation_);
    bid_[program] = raw;
    observer.on_program(program, raw);
    return raw;
  }

 private:
  std::vector<double> memory_;
  std::vector<double> bid_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t now_ = 0;
  const double* observation_ = nullptr;
};

struct Decision {
  int action_id = -1;  // the environment's action
  std::uint32_t action_vertex = 0;
  std::uint32_t path_length = 0;  // vertices visited, root and final action included
};

// Hooks a caller can observe a decision through (explain/ records traces with them). Every
// hook of NullObserver is empty and inlined away, so the untraced path is the same code.
struct NullObserver {
  void on_team(std::uint32_t /*team*/) {}
  void on_program(std::uint32_t /*program*/, double /*raw_bid*/) {}
  void on_edge(std::uint32_t /*team*/, std::uint32_t /*edge*/, double /*raw_bid*/) {}
  void on_winner(std::uint32_t /*team*/, std::uint32_t /*edge*/) {}
};

// NaN ranks as -inf.
inline double ranked_bid(double raw) {
  return std::isnan(raw) ? -std::numeric_limits<double>::infinity() : raw;
}

template <class Observer>
Decision decide(const CompiledAgent& agent, DecisionState& state, VertexRef root,
                const double* observation, Observer& observer) {
  Decision d;
  if (!root.is_team()) {
    d.action_vertex = root.index;
    d.action_id = agent.action_ids[root.index];
    d.path_length = 1;
    return d;
  }
  state.begin_decision(observation);
  std::uint32_t team = root.index;
  std::uint32_t length = 1;
  while (true) {
    observer.on_team(team);
    const ExecTeam& t = agent.teams[team];
    std::uint32_t best_edge = t.first_edge;
    double best = -std::numeric_limits<double>::infinity();
    for (std::uint32_t e = t.first_edge; e < t.first_edge + t.edge_count; ++e) {
      const double raw = state.bid(agent, agent.edges[e].program, observer);
      observer.on_edge(team, e, raw);
      const double ranked = ranked_bid(raw);
      if (ranked >= best) {
        best = ranked;
        best_edge = e;
      }
    }
    observer.on_winner(team, best_edge);
    ++length;
    const std::uint32_t dest = agent.edges[best_edge].destination;
    if (dest & kActionBit) {
      d.action_vertex = dest & ~kActionBit;
      d.action_id = agent.action_ids[d.action_vertex];
      d.path_length = length;
      return d;
    }
    team = dest;
  }
}

inline Decision decide(const CompiledAgent& agent, DecisionState& state, VertexRef root,
                       const double* observation) {
  NullObserver none;
  return decide(agent, state, root, observation, none);
}

}  // namespace tpgx::tpg
