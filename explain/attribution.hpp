#pragma once
// Why one decision of a trace: which beams it read (all others provably do not matter), how
// much each read beam contributed (Shapley values of the path margin, docs/explain.md), at which
// value of each read beam the action would change (bisection, confirmed by re-running the agent),
// whether the attribution is faithful, and which steps of an episode were the most fragile.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/tpg/agent.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "explain/trace.hpp"

namespace tpgx::explain {

// "Nothing in range": the value a beam takes when it is removed from a coalition.
inline constexpr double kBeamBaseline = 1.0;
// Margins are clamped to [-kMarginClamp, kMarginClamp] so the attributed quantity stays finite
// (bids of +inf and -inf are common).
inline constexpr double kMarginClamp = 1e6;

// Re-runs one recorded decision on modified observations. Construction checks that the agent
// reproduces the recorded path and action on the recorded observation (tpgx::ConfigError if not).
class StepProbe {
 public:
  StepProbe(const tpg::CompiledAgent& agent, const EpisodeTrace& trace, std::size_t step);

  const std::vector<double>& observation() const { return observation_; }
  const std::vector<std::uint16_t>& read_beams() const { return read_beams_; }
  int action_id() const { return action_id_; }

  // The engine's decision on `observation` (observation_size values).
  tpg::Decision decide(const double* observation);
  // The attributed quantity v: over the teams of the recorded path, the smallest clamped signed
  // margin of the recorded winner, min_t clamp(r(w_t) - max_{e != w_t} r(e)), bids evaluated on
  // `observation` (r = ranked bid; equal ranked bids give 0; a lone edge gives +kMarginClamp).
  // Positive: every recorded winner still wins outright. 0 for a root that is an action.
  double path_margin(const double* observation);

  struct Choice {
    std::uint32_t team, winner;  // winner: edge index within the team
  };
  const std::vector<Choice>& path() const { return path_; }
  const tpg::CompiledAgent& agent() const { return agent_; }
  tpg::VertexRef root() const { return root_; }

 private:
  const tpg::CompiledAgent& agent_;
  tpg::VertexRef root_;
  tpg::DecisionState state_;
  std::vector<double> observation_;
  std::vector<std::uint16_t> read_beams_;
  std::vector<Choice> path_;
  int action_id_ = 0;
};

// v of StepProbe::path_margin for coalitions of `players` (read beams): player i at its recorded
// value when on[i], else at kBeamBaseline, every other beam at its recorded value. A program's
// bid depends only on the beams it reads, and a team's clamped margin only on the players its
// edges' programs read, so each program runs once per combination of its players' states and
// each team's margin is computed once per combination of its players' states, both remembered:
// the values are path_margin's, bit for bit (v is the smallest team margin, and a minimum does
// not depend on the order), at a fraction of the cost (tested against path_margin).
class CoalitionMargin {
 public:
  CoalitionMargin(const StepProbe& probe, const std::vector<std::uint16_t>& players);
  // v of the coalition `on` (one flag per player).
  double operator()(const std::vector<char>& on);
  // The same, incrementally: start from `on`, then switch players on one at a time.
  double start(const std::vector<char>& on);
  double switch_on(std::size_t player);

 private:
  // Bits of `on` at `players` (indices into the players), as a key of 2^players.size() values.
  struct Subset {
    std::vector<std::uint32_t> players;
    std::vector<double> values;  // per key, when cached (at most kMaxCachedPlayers players)
    std::vector<char> known;
    void reserve_cache();
    std::size_t key(const std::vector<char>& on) const;
  };
  struct ProgramBids : Subset {
    std::uint32_t program = 0;
  };
  struct TeamMargin : Subset {
    std::uint32_t team = 0, winner = 0;
    std::vector<std::uint32_t> edge_programs;  // per edge: its entry in programs_
  };
  double bid(ProgramBids& p, const std::vector<char>& on);
  double margin(TeamMargin& t, const std::vector<char>& on);
  double smallest() const;

  const tpg::CompiledAgent& agent_;
  std::vector<std::uint16_t> players_;
  std::vector<double> observation_;  // the recorded one; players set per run, then restored
  std::vector<double> original_;
  std::vector<double> memory_;
  std::vector<ProgramBids> programs_;
  std::vector<TeamMargin> teams_;
  std::vector<std::vector<std::uint32_t>> teams_of_player_;
  std::vector<double> team_values_;  // the current margin of each team (incremental use)
  std::vector<char> on_;
};

// The step's decision with one beam set to other values, fast: the programs that do not read the
// beam keep their recorded bids (remembered once), the others run, and the path is followed by
// tpg::decide's rule (highest ranked bid, NaN as -inf, ties to the last edge). It searches the
// thresholds; every crossing reported is then confirmed by the engine itself (StepProbe::decide),
// and a test holds its decisions equal to the engine's.
class BeamSweep {
 public:
  explicit BeamSweep(const StepProbe& probe);
  void select(std::uint16_t beam);  // the beam that varies (the others at their recorded values)
  tpg::Decision decide(double value);

 private:
  double bid(std::uint32_t program);

  const tpg::CompiledAgent& agent_;
  tpg::VertexRef root_;
  std::vector<double> x_, original_, memory_;
  std::vector<double> recorded_bid_;
  std::vector<char> recorded_known_, reads_beam_;
  std::uint16_t beam_ = 0;
};

struct AttributionOptions {
  std::size_t exact_cap = 12;       // exact Shapley values up to this many players (read beams
                                    // not at the baseline; beams at it get exactly 0)
  std::size_t permutations = 2000;  // permutation samples above the cap
  std::uint64_t seed = 0;           // sampling stream (mixed with the trace seed and the step)
};

struct BeamAttribution {
  std::uint16_t beam = 0;
  double value = 0;    // the beam's recorded value
  double shapley = 0;  // its Shapley value for v with the baseline kBeamBaseline
};

struct Attribution {
  bool exact = true;                   // exact when active_beams <= exact_cap
  std::size_t active_beams = 0;        // read beams not recorded at the baseline (the players)
  std::size_t permutations = 0;        // when sampled
  std::uint64_t sampling_seed = 0;     // when sampled
  double value_all = 0;                // v(recorded observation)
  double value_baseline = 0;           // v(every read beam at kBeamBaseline)
  std::vector<BeamAttribution> beams;  // the read beams, ascending
};

// The sampling stream of step `step` of `trace` (explain_step and every caller that must give
// the same values use it).
std::uint64_t attribution_stream(const EpisodeTrace& trace, std::size_t step);

// Shapley values of v over the step's read beams (efficiency: they sum to value_all -
// value_baseline, exactly when exact, and for every sampled permutation as well). Beams recorded
// at the baseline are null players: exactly 0, and left out of the computation.
Attribution attribute(StepProbe& probe, const AttributionOptions& options, std::uint64_t stream);

// The nearest value of one beam, below or above its recorded value, at which the action changes.
struct Crossing {
  bool found = false;
  double threshold = 0;  // the action differs here ...
  double before = 0;     // ... and not here (the adjacent double on the recorded value's side)
  int new_action_id = 0;
  std::uint32_t new_action_vertex = 0;
  std::string new_action_label;  // filled by explain_step (needs the agent's labels)
};

struct BeamThreshold {
  std::uint16_t beam = 0;
  double value = 0;
  Crossing lower, upper;  // lowering the value toward 0, raising it toward 1
};

inline constexpr int kThresholdGrid = 256;  // [0, 1] is scanned at 257 evenly spaced values
// For every read beam, holding the others at their recorded values. Reported crossings are
// confirmed by re-running the agent at `threshold` and at `before`.
std::vector<BeamThreshold> counterfactual_thresholds(StepProbe& probe);

struct FragileStep {
  std::uint32_t step = 0;
  double margin = 0;       // the smallest margin along the step's path
  std::uint32_t team = 0;  // where it is
  int action_id = 0;
  std::string action_label;
};
// The `count` steps with the smallest path margins (ties: earlier step first). Steps whose
// root is an action have no margin and are left out.
std::vector<FragileStep> fragile_steps(const EpisodeTrace& trace, std::size_t count);

// Fidelity: setting the k read beams with the largest |Shapley value| to the baseline should
// change the action more often than setting k random read beams to it.
struct FidelityRow {
  std::size_t k = 0;
  std::uint64_t steps = 0;        // steps with more than k read beams
  double top_change_rate = 0;     // fraction of those steps where the top-k change the action
  double random_change_rate = 0;  // the same for k random read beams (mean of 16 draws a step)
};
// Over every step of the trace (or `max_steps` evenly spaced ones when nonzero).
std::vector<FidelityRow> fidelity_check(const tpg::CompiledAgent& agent, const EpisodeTrace& trace,
                                        std::size_t max_k, const AttributionOptions& options,
                                        std::size_t max_steps = 0);

struct StepExplanation {
  std::uint32_t step = 0;
  std::vector<std::uint16_t> read_beams;
  std::vector<std::uint32_t> unread_beams;  // every other beam: attribution exactly 0
  bool has_agent = false;                   // attribution and thresholds need the agent
  Attribution attribution;
  std::vector<BeamThreshold> thresholds;
};

// The agent must be the trace's (same hash: the caller checks). Without an agent (nullptr),
// only what the trace holds is reported.
StepExplanation explain_step(const tpg::Agent* agent, const EpisodeTrace& trace, std::size_t step,
                             const AttributionOptions& options = {});

inline constexpr const char* kWhyFormatName = "tpg-explain-why";
inline constexpr int kWhyFormatVersion = 1;
struct DecisionAnswer;
// The why document (docs/trace-format.md, "Why document"). `agent` labels the new actions and
// gives each edge's program as a formula; `answer` (answer.hpp), when given, is its "answer".
nlohmann::ordered_json why_to_json(const tpg::Agent* agent, const EpisodeTrace& trace,
                                   const StepExplanation& explanation,
                                   const std::vector<FragileStep>& fragile,
                                   const std::vector<FidelityRow>& fidelity,
                                   const DecisionAnswer* answer = nullptr);

// The sentence stating which quantity the Shapley values attribute (reports print it).
extern const char* const kAttributedQuantity;
// The sentence stating why the unread beams' attribution is exactly 0.
extern const char* const kUnreadBeamsStatement;

}  // namespace tpgx::explain
