#pragma once
// Decision traces: everything one episode's decisions depended on, step by step (the UAV state,
// the observation, every bid of every visited team, the programs run and the beams they read,
// the action, the rewards). Stored as flat arrays with index ranges (no per-step allocation), so
// recording costs little next to the simulation. JSON schema: docs/trace-format.md.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/env/env_config.hpp"
#include "core/env/episode.hpp"
#include "core/tpg/agent.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/util/csv.hpp"

namespace tpgx::explain {

// One outgoing edge of a visited team, in the team's edge order.
struct EdgeBid {
  std::uint32_t program = 0;
  double raw_bid = 0;     // register 0 of the program, NaN included
  double ranked_bid = 0;  // the value the team compares: NaN -> -inf
  tpg::VertexRef destination;
};

// One team of a decision's path.
struct TeamVisit {
  std::uint32_t team = 0;
  std::uint32_t first_bid = 0, bid_count = 0;  // into EpisodeTrace::bids, one per edge
  std::uint32_t winner = 0;                    // the winning edge's index within the team
  double margin = 0;  // winner's ranked bid - runner-up's (0 when equal, +inf when alone)
};

// One value an executed program's effective lines read.
struct BeamRead {
  std::uint16_t beam = 0;
  double value = 0;
};

// One program run during a decision (a program shared by several edges runs once).
struct ProgramRun {
  std::uint32_t program = 0;
  double raw_bid = 0;
  std::uint32_t effective_lines = 0;
  std::uint32_t first_read = 0, read_count = 0;  // into EpisodeTrace::reads: its read set
};

// One step: the state the decision saw, the decision, and what the action led to.
struct TraceStep {
  std::uint32_t step = 0;                          // steps taken before this decision
  double time = 0, x = 0, y = 0, vx = 0, vy = 0;   // before the action
  std::uint32_t first_visit = 0, visit_count = 0;  // into EpisodeTrace::visits (the path)
  std::uint32_t first_run = 0, run_count = 0;      // into EpisodeTrace::runs, in run order
  int action_id = 0;
  std::uint32_t action_vertex = 0;
  std::string action_label;
  double tpg_score = 0;                // the episode's TPG score after the action
  double ppo_reward = 0;               // the PPO reward of this step
  double ppo_return = 0;               // the sum of PPO rewards up to and including this step
  Outcome outcome = Outcome::Running;  // after the action
};

// Who acted: a TPG agent (paths, bids, programs) or a PPO model (logits; no path).
enum class TracePolicy : std::uint8_t { kTpg, kPpo };

struct EpisodeTrace {
  TracePolicy policy = TracePolicy::kTpg;
  std::string agent_hash;  // tpg::agent_hash of the agent that acted (PPO: ppo_model_hash)
  env::EnvConfig config;   // the environment (a forest or a corridor: core/env)
  std::uint64_t seed = 0;
  std::uint32_t root = 0;  // index into the agent's roots
  tpg::VertexRef root_vertex;
  std::uint32_t observation_size = 0;  // == config.observation_size()
  // false: decisions on recorded observations of any environment (observation_trace.hpp), with
  // no simulator behind them: no state, distances, rewards or outcome, and `config` unused.
  bool has_environment = true;

  std::vector<TraceStep> steps;
  std::vector<double> observations;  // steps x observation_size, normalised to [0, 1]
  std::vector<double> distances;     // steps x observation_size, metres
  std::vector<TeamVisit> visits;
  std::vector<EdgeBid> bids;
  std::vector<ProgramRun> runs;
  std::vector<BeamRead> reads;
  std::uint32_t action_count = 0;  // PPO: logits per step (the policy's outputs)
  std::vector<float> logits;       // PPO: steps x action_count, the float32 logits it acted on

  Outcome outcome = Outcome::Running;
  double final_time = 0, final_x = 0, final_y = 0, final_vx = 0, final_vy = 0;
  double tpg_score = 0, ppo_return = 0;

  std::span<const double> observation(std::size_t step) const {
    return {observations.data() + step * observation_size, observation_size};
  }
  std::span<const double> distance(std::size_t step) const {
    return {distances.data() + step * observation_size, observation_size};
  }
  std::span<const TeamVisit> path(std::size_t step) const {
    return {visits.data() + steps[step].first_visit, steps[step].visit_count};
  }
  std::span<const EdgeBid> edges(const TeamVisit& visit) const {
    return {bids.data() + visit.first_bid, visit.bid_count};
  }
  std::span<const ProgramRun> programs(std::size_t step) const {
    return {runs.data() + steps[step].first_run, steps[step].run_count};
  }
  std::span<const BeamRead> read_values(const ProgramRun& run) const {
    return {reads.data() + run.first_read, run.read_count};
  }
  std::span<const float> step_logits(std::size_t step) const {
    return {logits.data() + step * action_count, action_count};
  }
  // The union of the read sets of the step's programs, ascending.
  std::vector<std::uint16_t> read_beams(std::size_t step) const;
};

// The label of action vertex `vertex` in `trace`'s setting: the agent's own label, else the
// forest's (an empty label for recorded observations of another environment).
std::string trace_action_label(const tpg::Agent& agent, const EpisodeTrace& trace,
                               std::uint32_t vertex);

// What every recorder (TPG, PPO) writes from the simulator: the agent's state of a step before
// its decision, and the episode's end (outcome, final state, scores).
void record_uav_state(TraceStep& step, const env::Episode& env);
void record_episode_end(EpisodeTrace& trace, const env::Episode& env, double ppo_return);

// Plays the episode of `seed` from root index `root` and records every decision. Throws
// tpgx::ConfigError when the agent does not fit the environment or the root does not exist.
EpisodeTrace trace_episode(const tpg::Agent& agent, const env::EnvConfig& config,
                           std::uint64_t seed, std::uint32_t root = 0);
// The same with the agent's hash and compiled form given (benchmarks, repeated traces).
EpisodeTrace trace_episode(const tpg::Agent& agent, const tpg::CompiledAgent& compiled,
                           const std::string& agent_hash, const env::EnvConfig& config,
                           std::uint64_t seed, std::uint32_t root);
// The decisions of root index `root` on every row of `table` (recorded observations of any
// environment: the row width must be the agent's observation size), as a trace without an
// environment: step k is row k; no state, distances, rewards or outcome. Throws
// tpgx::ConfigError when the width does not fit or the root does not exist.
EpisodeTrace trace_observations(const tpg::Agent& agent, const ObservationTable& table,
                                std::uint32_t root = 0);
// Records into `trace`, replacing its content but keeping its arrays' capacity, so that
// repeated traces (one EpisodeTrace reused, as a MuJoCo mjData is) allocate nothing once warm.
void trace_episode_into(EpisodeTrace& trace, const tpg::Agent& agent,
                        const tpg::CompiledAgent& compiled, const std::string& agent_hash,
                        const env::EnvConfig& config, std::uint64_t seed, std::uint32_t root);

}  // namespace tpgx::explain
