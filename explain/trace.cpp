#include "explain/trace.hpp"

#include <algorithm>

#include "core/tpg/agent_file.hpp"
#include "core/tpg/decision.hpp"
#include "core/util/json_config.hpp"
#include "explain/episode.hpp"

namespace tpgx::explain {
namespace {

// Records a decision through tpg::decide's observer hooks and the episode loop's step hooks.
class TraceRecorder {
 public:
  TraceRecorder(EpisodeTrace& trace, const tpg::CompiledAgent& agent,
                const std::vector<std::string>& labels, std::size_t max_steps)
      : trace_(trace), agent_(agent), labels_(labels), max_steps_(max_steps) {}

  void before_decision(const env::Episode& env) {
    TraceStep& s = begin_step(env.observation(), static_cast<std::uint32_t>(env.steps()));
    const std::uint32_t n = trace_.observation_size;
    trace_.distances.insert(trace_.distances.end(), env.readings(), env.readings() + n);
    record_uav_state(s, env);
  }

  // A decision on a recorded observation (no environment): begin_step, decide, end_decision.
  TraceStep& begin_step(const double* observation, std::uint32_t step) {
    const std::uint32_t n = trace_.observation_size;
    observation_ = observation;
    trace_.observations.insert(trace_.observations.end(), observation_, observation_ + n);
    TraceStep& s = trace_.steps.emplace_back();
    s.step = step;
    s.first_visit = static_cast<std::uint32_t>(trace_.visits.size());
    s.first_run = static_cast<std::uint32_t>(trace_.runs.size());
    return s;
  }
  void end_decision(const tpg::Decision& decision) {
    TraceStep& s = trace_.steps.back();
    s.visit_count = static_cast<std::uint32_t>(trace_.visits.size()) - s.first_visit;
    s.run_count = static_cast<std::uint32_t>(trace_.runs.size()) - s.first_run;
    s.action_id = decision.action_id;
    s.action_vertex = decision.action_vertex;
    s.action_label = labels_[decision.action_vertex];
  }

  void on_team(std::uint32_t team) {
    trace_.visits.push_back({team, static_cast<std::uint32_t>(trace_.bids.size()), 0, 0, 0});
  }

  void on_program(std::uint32_t program, double raw_bid) {
    const tpg::ExecProgram& p = agent_.programs[program];
    trace_.runs.push_back({program, raw_bid, p.line_count,
                           static_cast<std::uint32_t>(trace_.reads.size()), p.read_count});
    for (std::uint32_t r = p.first_read; r < p.first_read + p.read_count; ++r) {
      const std::uint16_t beam = agent_.read_pool[r];
      trace_.reads.push_back({beam, observation_[beam]});
    }
  }

  void on_edge(std::uint32_t /*team*/, std::uint32_t edge, double raw_bid) {
    trace_.bids.push_back({agent_.edges[edge].program, raw_bid, tpg::ranked_bid(raw_bid),
                           edge_destination(agent_, edge)});
    ++trace_.visits.back().bid_count;
  }

  void on_winner(std::uint32_t team, std::uint32_t edge) {
    TeamVisit& visit = trace_.visits.back();
    visit.winner = edge - agent_.teams[team].first_edge;
    TopTwoBids top;
    for (const EdgeBid& bid : trace_.edges(visit)) top.add(bid.ranked_bid);
    visit.margin = top.margin();
  }

  void after_step(const env::Episode& env, const tpg::Decision& decision) {
    end_decision(decision);
    TraceStep& s = trace_.steps.back();
    ppo_return_ += env.last_ppo_reward();
    s.tpg_score = env.tpg_score();
    s.ppo_reward = env.last_ppo_reward();
    s.ppo_return = ppo_return_;
    s.outcome = env.outcome();
    // Paths are alike from step to step: size the arrays from the first one (untouched
    // capacity costs no memory), instead of copying them as they grow.
    if (trace_.steps.size() == 1) {
      reserve_like_first_step(trace_.visits);
      reserve_like_first_step(trace_.bids);
      reserve_like_first_step(trace_.runs);
      reserve_like_first_step(trace_.reads);
    }
  }

 private:
  EpisodeTrace& trace_;
  const tpg::CompiledAgent& agent_;
  const std::vector<std::string>& labels_;
  template <class T>
  void reserve_like_first_step(std::vector<T>& v) const {
    v.reserve(std::max(v.capacity(), v.size() * max_steps_ * 5 / 4));
  }

  const double* observation_ = nullptr;
  std::size_t max_steps_;
  double ppo_return_ = 0;
};

}  // namespace

void record_uav_state(TraceStep& step, const env::Episode& env) {
  const env::EpisodeState state = env.state();
  step.time = state.time;
  step.x = state.x;
  step.y = state.y;
  step.vx = state.vx;
  step.vy = state.vy;
}

void record_episode_end(EpisodeTrace& trace, const env::Episode& env, double ppo_return) {
  const env::EpisodeState state = env.state();
  trace.outcome = env.outcome();
  trace.final_time = state.time;
  trace.final_x = state.x;
  trace.final_y = state.y;
  trace.final_vx = state.vx;
  trace.final_vy = state.vy;
  trace.tpg_score = env.tpg_score();
  trace.ppo_return = ppo_return;
}

std::vector<std::uint16_t> EpisodeTrace::read_beams(std::size_t step) const {
  std::vector<std::uint16_t> beams;
  for (const ProgramRun& run : programs(step))
    for (const BeamRead& read : read_values(run)) beams.push_back(read.beam);
  std::sort(beams.begin(), beams.end());
  beams.erase(std::unique(beams.begin(), beams.end()), beams.end());
  return beams;
}

std::string trace_action_label(const tpg::Agent& agent, const EpisodeTrace& trace,
                               std::uint32_t vertex) {
  if (trace.has_environment) return action_vertex_label(agent, trace.config, vertex);
  return agent.actions.at(vertex).label;
}

EpisodeTrace trace_episode(const tpg::Agent& agent, const env::EnvConfig& config,
                           std::uint64_t seed, std::uint32_t root) {
  (void)root_vertex(agent, root);  // before hashing and compiling
  return trace_episode(agent, tpg::compile_agent(agent), tpg::agent_hash(agent), config, seed,
                       root);
}

EpisodeTrace trace_episode(const tpg::Agent& agent, const tpg::CompiledAgent& compiled,
                           const std::string& agent_hash, const env::EnvConfig& config,
                           std::uint64_t seed, std::uint32_t root) {
  EpisodeTrace trace;
  trace_episode_into(trace, agent, compiled, agent_hash, config, seed, root);
  return trace;
}

EpisodeTrace trace_observations(const tpg::Agent& agent, const ObservationTable& table,
                                std::uint32_t root) {
  if (table.width != static_cast<std::size_t>(agent.observation_size))
    throw ConfigError((table.origin.empty() ? std::string() : table.origin + ": ") +
                      "the observations have " + std::to_string(table.width) +
                      " values per row but the agent reads " +
                      std::to_string(agent.observation_size));
  EpisodeTrace trace;
  trace.has_environment = false;
  trace.agent_hash = tpg::agent_hash(agent);
  trace.root = root;
  trace.root_vertex = root_vertex(agent, root);
  trace.observation_size = static_cast<std::uint32_t>(agent.observation_size);
  forest::ForestConfig unused;  // no environment, but kept consistent
  unused.n_lidar_beams = agent.observation_size;
  trace.config = unused;
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  std::vector<std::string> labels;
  for (const tpg::ActionVertex& a : agent.actions) labels.push_back(a.label);
  tpg::DecisionState state(compiled);
  TraceRecorder recorder(trace, compiled, labels, 1);
  trace.steps.reserve(table.rows());
  trace.observations.reserve(table.values.size());
  for (std::size_t i = 0; i < table.rows(); ++i) {
    recorder.begin_step(table.row(i), static_cast<std::uint32_t>(i));
    recorder.end_decision(tpg::decide(compiled, state, trace.root_vertex, table.row(i), recorder));
  }
  return trace;
}

void trace_episode_into(EpisodeTrace& trace, const tpg::Agent& agent,
                        const tpg::CompiledAgent& compiled, const std::string& agent_hash,
                        const env::EnvConfig& config, std::uint64_t seed, std::uint32_t root) {
  check_agent_fits(agent, config);
  trace.agent_hash = agent_hash;
  trace.config = config;
  trace.seed = seed;
  trace.root = root;
  trace.root_vertex = root_vertex(agent, root);
  trace.observation_size = static_cast<std::uint32_t>(config.observation_size());
  trace.steps.clear();
  trace.observations.clear();
  trace.distances.clear();
  trace.visits.clear();
  trace.bids.clear();
  trace.runs.clear();
  trace.reads.clear();
  const std::size_t max_steps = static_cast<std::size_t>(std::max(config.max_steps(), 1));
  trace.steps.reserve(max_steps);
  trace.observations.reserve(max_steps * trace.observation_size);
  trace.distances.reserve(max_steps * trace.observation_size);

  std::vector<std::string> labels;
  for (std::uint32_t v = 0; v < agent.actions.size(); ++v)
    labels.push_back(action_vertex_label(agent, config, v));
  tpg::DecisionState state(compiled);
  TraceRecorder recorder(trace, compiled, labels, max_steps);
  env::with_episode(config, [&](auto& env) {
    trace.outcome = play_episode(compiled, state, env, seed, trace.root_vertex, recorder);
    record_episode_end(trace, env, trace.steps.empty() ? 0.0 : trace.steps.back().ppo_return);
  });
}

}  // namespace tpgx::explain
