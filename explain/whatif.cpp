#include "explain/whatif.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <mutex>

#include "core/forest/actions.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/util/json_config.hpp"
#include "core/util/thread_pool.hpp"
#include "explain/episode.hpp"
#include "explain/json_values.hpp"
#include "explain/prune.hpp"

namespace tpgx::explain {

const char* const kImportanceStatement =
    "importance of step k = the largest minus the smallest TPG score (-25 collision, +100 goal, "
    "else final y - goal y at truncation) over the episodes in which each action is taken at k "
    "(held for `hold` steps) and the agent's policy acts afterwards; 0 means no single choice at "
    "k changes the episode's score, it does not mean the step is unimportant for other "
    "quantities; critical steps are ranked by importance, then by the spread of final y (m) over "
    "the alternatives (which separates steps whose alternatives all end alike), then by regret";

namespace {

using ojson = nlohmann::ordered_json;

// The part of the episode state that the UAV's actions change; with the step count it fixes
// the whole state (trees move by time alone), hence every later observation and decision.
struct UavBits {
  std::uint64_t x = 0, y = 0, vx = 0, vy = 0;
  int steps = 0;
  bool operator==(const UavBits&) const = default;
};

UavBits bits_of(const forest::ForestEnv& env) {
  return {std::bit_cast<std::uint64_t>(env.x()), std::bit_cast<std::uint64_t>(env.y()),
          std::bit_cast<std::uint64_t>(env.vx()), std::bit_cast<std::uint64_t>(env.vy()),
          env.steps()};
}

AlternativeOutcome outcome_of(const forest::ForestEnv& env) {
  return {env.outcome(), static_cast<std::uint32_t>(env.steps()), env.y(), env.tpg_score()};
}

struct Recorded {
  std::vector<UavBits> states;  // before step j, j = 0..n (n: after the last step)
  std::vector<int> actions;
  AlternativeOutcome end;
};

// The agent that plays the rollouts: the trace's root policy, exact-pruned with shortcuts.
struct RolloutAgent {
  tpg::CompiledAgent compiled;
  tpg::VertexRef root;
};

RolloutAgent rollout_agent(const tpg::Agent& agent, const EpisodeTrace& trace, bool shortcuts) {
  check_agent_fits(agent, trace.config);
  if (!(root_vertex(agent, trace.root) == trace.root_vertex))
    throw ConfigError("the agent's root " + std::to_string(trace.root) + " is " +
                      vertex_name(agent.roots[trace.root]) + ", the trace's is " +
                      vertex_name(trace.root_vertex) + " (is it the trace's agent?)");
  if (!shortcuts) return {tpg::compile_agent(agent), trace.root_vertex};
  const tpg::Agent policy = tpg::extract_policy(agent, trace.root_vertex);
  const tpg::Agent pruned = prune_exact(policy).agent;
  return {tpg::compile_agent(pruned), pruned.roots.at(0)};
}

// Replays the recorded actions, checks the trace's states bit for bit and that the rollout agent
// chooses every recorded action.
Recorded replay_recorded(const RolloutAgent& agent, const EpisodeTrace& trace) {
  if (trace.steps.empty()) throw ConfigError("the trace has no step");
  Recorded r;
  forest::ForestEnv env(trace.config.require_forest("whatif"));
  env.reset(trace.seed);
  tpg::DecisionState state(agent.compiled);
  for (std::size_t j = 0; j < trace.steps.size(); ++j) {
    const TraceStep& s = trace.steps[j];
    const UavBits b = bits_of(env);
    const UavBits recorded{std::bit_cast<std::uint64_t>(s.x), std::bit_cast<std::uint64_t>(s.y),
                           std::bit_cast<std::uint64_t>(s.vx), std::bit_cast<std::uint64_t>(s.vy),
                           static_cast<int>(s.step)};
    if (env.done() || !(b == recorded))
      throw ConfigError("trace step " + std::to_string(j) +
                        ": the recorded UAV state does not replay from the trace's env and seed");
    const int chosen = tpg::decide(agent.compiled, state, agent.root, env.observation()).action_id;
    if (chosen != s.action_id)
      throw ConfigError("trace step " + std::to_string(j) + ": the agent chooses action " +
                        std::to_string(chosen) + ", the trace recorded " +
                        std::to_string(s.action_id) +
                        " (is it the trace's agent? try trace --verify)");
    r.states.push_back(b);
    r.actions.push_back(s.action_id);
    env.step(s.action_id);
  }
  if (!env.done() || env.outcome() != trace.outcome)
    throw ConfigError("the trace's outcome does not replay from its env and seed");
  r.states.push_back(bits_of(env));
  r.end = outcome_of(env);
  return r;
}

// One thread's rollouts: a cursor on the recorded episode (advanced by the recorded actions, so
// any step's state is a copy away) and a scratch environment for the alternatives.
class Roller {
 public:
  Roller(const RolloutAgent& agent, const EpisodeTrace& trace, const Recorded& recorded,
         const WhatifOptions& options)
      : agent_(agent),
        recorded_(recorded),
        options_(options),
        seed_(trace.seed),
        nb_actions_(trace.config.nb_actions()),
        state_(agent.compiled),
        cursor_(trace.config.require_forest("whatif")),
        alt_(*trace.config.forest()) {
    cursor_.reset(seed_);
  }

  void run_step(std::uint32_t k, StepWhatif& out) {
    if (static_cast<std::uint32_t>(cursor_.steps()) > k) cursor_.reset(seed_);
    while (static_cast<std::uint32_t>(cursor_.steps()) < k)
      cursor_.step(recorded_.actions[cursor_.steps()]);
    out.step = k;
    out.agent_action = recorded_.actions[k];
    out.alternatives.assign(static_cast<std::size_t>(nb_actions_), AlternativeOutcome{});
    seen_.clear();
    for (int a = 0; a < nb_actions_; ++a) {
      ++counts.alternatives;
      alt_ = cursor_;
      for (std::uint32_t i = 0; i < options_.hold && !alt_.done(); ++i) {
        alt_.step(a);
        ++counts.simulated_steps;
      }
      AlternativeOutcome& result = out.alternatives[static_cast<std::size_t>(a)];
      if (alt_.done()) {
        result = outcome_of(alt_);
        continue;
      }
      if (options_.shortcuts) {
        if (rejoined(alt_)) {
          ++counts.rejoined;
          result = recorded_.end;
          continue;
        }
        const UavBits key = bits_of(alt_);
        const auto same =
            std::find_if(seen_.begin(), seen_.end(), [&](const auto& s) { return s.first == key; });
        if (same != seen_.end()) {
          ++counts.shared;
          result = out.alternatives[static_cast<std::size_t>(same->second)];
          continue;
        }
        seen_.emplace_back(key, a);
      }
      ++counts.rollouts;
      result = play_out();
    }
  }

  RolloutCounts counts;

 private:
  // The recorded trajectory's state at the same step, bit for bit: the rest is the recorded rest.
  bool rejoined(const forest::ForestEnv& env) const {
    const std::size_t j = static_cast<std::size_t>(env.steps());
    return j + 1 < recorded_.states.size() && bits_of(env) == recorded_.states[j];
  }

  AlternativeOutcome play_out() {
    while (!alt_.done()) {
      if (options_.shortcuts && rejoined(alt_)) {
        ++counts.rejoined;
        return recorded_.end;
      }
      alt_.step(tpg::decide(agent_.compiled, state_, agent_.root, alt_.observation()).action_id);
      ++counts.simulated_steps;
    }
    return outcome_of(alt_);
  }

  const RolloutAgent& agent_;
  const Recorded& recorded_;
  const WhatifOptions& options_;
  std::uint64_t seed_;
  int nb_actions_;
  tpg::DecisionState state_;
  forest::ForestEnv cursor_, alt_;
  std::vector<std::pair<UavBits, int>> seen_;  // this step's states after the hold, first action
};

// Best: the highest score, then the larger final y, then the fewer steps, then the lower id.
bool better(const AlternativeOutcome& a, const AlternativeOutcome& b) {
  if (a.tpg_score != b.tpg_score) return a.tpg_score > b.tpg_score;
  if (a.final_y != b.final_y) return a.final_y > b.final_y;
  return a.steps < b.steps;
}

void summarise_step(StepWhatif& s) {
  double lo = s.alternatives.front().tpg_score;
  double y_lo = s.alternatives.front().final_y, y_hi = y_lo;
  s.best_action = 0;
  s.goals = s.collisions = s.truncations = 0;
  for (std::size_t a = 0; a < s.alternatives.size(); ++a) {
    const AlternativeOutcome& o = s.alternatives[a];
    lo = std::min(lo, o.tpg_score);
    y_lo = std::min(y_lo, o.final_y);
    y_hi = std::max(y_hi, o.final_y);
    if (better(o, s.alternatives[static_cast<std::size_t>(s.best_action)]))
      s.best_action = static_cast<int>(a);
    s.goals += o.outcome == forest::Outcome::Goal;
    s.collisions += o.outcome == forest::Outcome::Collision;
    s.truncations += o.outcome == forest::Outcome::Truncated;
  }
  s.best_score = s.alternatives[static_cast<std::size_t>(s.best_action)].tpg_score;
  s.importance = s.best_score - lo;
  s.distance_spread = y_hi - y_lo;
  const double own = s.alternatives.at(static_cast<std::size_t>(s.agent_action)).tpg_score;
  s.regret = s.best_score - own;
  s.agent_among_best = own == s.best_score;
}

const char* outcome_text(forest::Outcome o) { return forest::outcome_name(o); }

ojson outcome_json(const AlternativeOutcome& o) {
  return ojson{{"outcome", outcome_text(o.outcome)},
               {"steps", o.steps},
               {"final_y", json_double<ojson>(o.final_y)},
               {"tpg_score", json_double<ojson>(o.tpg_score)}};
}

}  // namespace

std::vector<std::uint32_t> critical_steps(const std::vector<StepWhatif>& steps, std::size_t count) {
  std::vector<std::uint32_t> order(steps.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (steps[a].importance != steps[b].importance)
      return steps[a].importance > steps[b].importance;
    if (steps[a].distance_spread != steps[b].distance_spread)
      return steps[a].distance_spread > steps[b].distance_spread;
    return steps[a].regret > steps[b].regret;
  });
  if (order.size() > count) order.resize(count);
  return order;
}

PointOfNoReturn point_of_no_return(const AlternativeOutcome& recorded,
                                   const std::vector<StepWhatif>& steps,
                                   std::uint32_t last_trace_step) {
  PointOfNoReturn p;
  p.applies = recorded.outcome == forest::Outcome::Collision;
  if (!p.applies || steps.empty()) return p;
  for (const StepWhatif& s : steps) {
    if (s.collisions < s.alternatives.size()) {
      p.has_rescue = true;
      p.last_rescue_step = s.step;
      p.rescue_action = s.best_action;
    }
    if (s.goals > 0) {
      p.has_goal_rescue = true;
      p.last_goal_step = s.step;
    }
  }
  const std::uint32_t first = steps.front().step, last = steps.back().step;
  if (!p.has_rescue) {
    p.found = true;
    p.step = first;
    p.at_or_before = first > 0;
  } else if (p.last_rescue_step < last) {
    p.found = true;
    p.step = p.last_rescue_step + 1;
  } else if (last == last_trace_step) {
    p.last_step_rescuable = true;  // the very last decision could still avoid the collision
  }
  // else: the examined range ends while a rescue is still possible; the point lies beyond it.
  return p;
}

WhatifResult whatif(const tpg::Agent& agent, const EpisodeTrace& trace,
                    const WhatifOptions& options) {
  if (options.hold == 0) throw ConfigError("--hold must be at least 1");
  const RolloutAgent rollout = rollout_agent(agent, trace, options.shortcuts);
  const Recorded recorded = replay_recorded(rollout, trace);
  const std::uint32_t n = static_cast<std::uint32_t>(trace.steps.size());
  if (options.first_step >= n || options.last_step < options.first_step)
    throw ConfigError("--steps " + std::to_string(options.first_step) + ".." +
                      std::to_string(options.last_step) + ": the trace has steps 0.." +
                      std::to_string(n - 1));
  WhatifResult r;
  r.agent_hash = trace.agent_hash;
  r.seed = trace.seed;
  r.root = trace.root;
  r.hold = options.hold;
  r.shortcuts = options.shortcuts;
  r.first_step = options.first_step;
  r.last_step = std::min(options.last_step, n - 1);
  r.recorded = recorded.end;
  r.steps.resize(r.last_step - r.first_step + 1);

  const std::size_t total = r.steps.size();
  std::vector<RolloutCounts> counts(static_cast<std::size_t>(std::max(1, options.threads)));
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  ThreadPool pool(std::max(1, options.threads));
  pool.parallel_for(total, [&](int thread) {
    auto roller = std::make_shared<Roller>(rollout, trace, recorded, options);
    auto* slot = &counts[static_cast<std::size_t>(thread)];
    return [&, roller, slot](std::size_t i) {
      roller->run_step(r.first_step + static_cast<std::uint32_t>(i), r.steps[i]);
      summarise_step(r.steps[i]);
      *slot = roller->counts;
      const std::size_t finished = ++done;
      if (options.progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(finished, total);
      }
    };
  });
  for (const RolloutCounts& c : counts) {
    r.counts.alternatives += c.alternatives;
    r.counts.rollouts += c.rollouts;
    r.counts.simulated_steps += c.simulated_steps;
    r.counts.rejoined += c.rejoined;
    r.counts.shared += c.shared;
  }
  r.point_of_no_return = point_of_no_return(r.recorded, r.steps, n - 1);
  r.critical = critical_steps(r.steps, options.critical_count);
  return r;
}

ojson whatif_to_json(const EpisodeTrace& trace, const WhatifResult& r) {
  ojson j = document_header(kWhatifFormatName, kWhatifFormatVersion, r.agent_hash);
  j["seed"] = r.seed;
  j["root"] = r.root;
  j["hold"] = r.hold;
  j["actions"] = trace.config.nb_actions();
  j["first_step"] = r.first_step;
  j["last_step"] = r.last_step;
  j["recorded"] = outcome_json(r.recorded);
  j["importance"] = kImportanceStatement;

  const PointOfNoReturn& p = r.point_of_no_return;
  if (!p.applies) {
    j["point_of_no_return"] = nullptr;
  } else {
    ojson pnr{{"step", p.found ? ojson(p.step) : ojson(nullptr)},
              {"at_or_before", p.at_or_before},
              {"last_step_rescuable", p.last_step_rescuable},
              {"last_rescue_step", p.has_rescue ? ojson(p.last_rescue_step) : ojson(nullptr)},
              {"rescue_action", p.has_rescue ? ojson(p.rescue_action) : ojson(nullptr)}};
    if (p.has_rescue) {
      pnr["rescue_action_label"] = trace.config.action_label(p.rescue_action);
      const StepWhatif& s = r.steps[p.last_rescue_step - r.first_step];
      pnr["rescue_outcome"] =
          outcome_json(s.alternatives[static_cast<std::size_t>(p.rescue_action)]);
    }
    pnr["last_goal_step"] = p.has_goal_rescue ? ojson(p.last_goal_step) : ojson(nullptr);
    j["point_of_no_return"] = std::move(pnr);
  }

  auto step_summary = [&](const StepWhatif& s) {
    const auto& own = s.alternatives[static_cast<std::size_t>(s.agent_action)];
    const auto& best = s.alternatives[static_cast<std::size_t>(s.best_action)];
    return ojson{{"step", s.step},
                 {"importance", json_double<ojson>(s.importance)},
                 {"distance_spread", json_double<ojson>(s.distance_spread)},
                 {"agent_action", s.agent_action},
                 {"agent_action_label", trace.steps[s.step].action_label},
                 {"agent_outcome", outcome_json(own)},
                 {"best_action", s.best_action},
                 {"best_action_label", trace.config.action_label(s.best_action)},
                 {"best_outcome", outcome_json(best)},
                 {"agent_among_best", s.agent_among_best},
                 {"regret", json_double<ojson>(s.regret)}};
  };
  ojson critical = ojson::array();
  for (std::uint32_t i : r.critical) critical.push_back(step_summary(r.steps[i]));
  j["critical"] = std::move(critical);

  std::size_t among = 0;
  for (const StepWhatif& s : r.steps) among += s.agent_among_best;
  j["agent_among_best_steps"] = among;

  ojson steps = ojson::array();
  for (const StepWhatif& s : r.steps) {
    ojson alternatives = ojson::array();  // per action id: [outcome, steps, final_y]
    for (const AlternativeOutcome& o : s.alternatives)
      alternatives.push_back(
          ojson::array({outcome_text(o.outcome), o.steps, json_double<ojson>(o.final_y)}));
    steps.push_back(ojson{{"step", s.step},
                          {"agent_action", s.agent_action},
                          {"importance", json_double<ojson>(s.importance)},
                          {"distance_spread", json_double<ojson>(s.distance_spread)},
                          {"best_action", s.best_action},
                          {"best_score", json_double<ojson>(s.best_score)},
                          {"regret", json_double<ojson>(s.regret)},
                          {"agent_among_best", s.agent_among_best},
                          {"goals", s.goals},
                          {"collisions", s.collisions},
                          {"truncations", s.truncations},
                          {"alternatives", std::move(alternatives)}});
  }
  j["steps"] = std::move(steps);
  j["rollouts"] =
      ojson{{"shortcuts", r.shortcuts},      {"alternatives", r.counts.alternatives},
            {"rollouts", r.counts.rollouts}, {"simulated_steps", r.counts.simulated_steps},
            {"rejoined", r.counts.rejoined}, {"shared", r.counts.shared}};
  return j;
}

}  // namespace tpgx::explain
