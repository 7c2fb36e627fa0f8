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

 private:
  struct Choice {
    std::uint32_t team, winner;  // winner: edge index within the team
  };
  const tpg::CompiledAgent& agent_;
  tpg::VertexRef root_;
  tpg::DecisionState state_;
  std::vector<double> observation_;
  std::vector<std::uint16_t> read_beams_;
  std::vector<Choice> path_;
  int action_id_ = 0;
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
// The why document (docs/trace-format.md, "Why document"). `agent` labels the new actions.
nlohmann::ordered_json why_to_json(const tpg::Agent* agent, const EpisodeTrace& trace,
                                   const StepExplanation& explanation,
                                   const std::vector<FragileStep>& fragile,
                                   const std::vector<FidelityRow>& fidelity);

// The sentence stating which quantity the Shapley values attribute (reports print it).
extern const char* const kAttributedQuantity;
// The sentence stating why the unread beams' attribution is exactly 0.
extern const char* const kUnreadBeamsStatement;

}  // namespace tpgx::explain
