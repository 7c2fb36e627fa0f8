#pragma once
// The answer first: one short paragraph per decision that says why this action, built from the
// same numbers as the tables that follow it (the trace's path and margins, the step's Shapley
// values and counterfactual thresholds): the action, the team whose choice picked it and its
// margin, the closest call on the path, the two or three beams that matter most (value, distance,
// direction), the nearest threshold that would flip the action, and the certified radius when
// one was computed. The paragraph is generated from the DecisionAnswer fields alone, so a test
// can hold every number of the text against the why document.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/tpg/agent.hpp"
#include "explain/attribution.hpp"
#include "explain/input_names.hpp"
#include "explain/trace.hpp"

namespace tpgx::explain {

struct AnswerBeam {
  std::uint16_t beam = 0;
  double value = 0;     // the observation value the programs read
  double distance = 0;  // metres (NaN without an environment)
  double shapley = 0;
};

struct AnswerFlip {
  std::uint16_t beam = 0;
  bool lower = true;              // lowering the value (a closer obstacle) or raising it
  double value = 0;               // recorded
  double threshold = 0;           // where the action changes
  double distance = 0;            // metres at the recorded value (NaN without an environment)
  double threshold_distance = 0;  // metres at the threshold (NaN without an environment)
  int new_action_id = 0;
  std::string new_action_label;
};

struct DecisionAnswer {
  std::uint32_t step = 0;
  int action_id = 0;
  std::string action_label;
  bool has_path = false;  // false: the root is an action vertex, no team decided anything
  // The team that picked the action (the last team of the path): its winning edge and program,
  // the winner's ranked bid, the runner-up's (edge, ranked bid) and the margin between them.
  std::uint32_t team = 0, edge = 0, program = 0;
  double bid = 0;
  bool has_runner_up = false;  // false: a team with one edge (margin +inf)
  std::uint32_t runner_up_edge = 0, runner_up_program = 0;
  double runner_up_bid = 0;
  double margin = 0;
  // The smallest margin along the path, and where (told when it is not the deciding team's).
  std::uint32_t weakest_team = 0;
  double weakest_margin = 0;
  std::size_t read_beam_count = 0;
  bool has_attribution = false;
  std::vector<AnswerBeam> top_beams;  // up to kAnswerBeams by |Shapley|, nonzero values only
  std::optional<AnswerFlip> nearest_flip;
  // Hook for issue 20: the largest L-infinity perturbation of the read beams (metres) proven not
  // to change the decision. Filled by the caller when computed; the paragraph says it then.
  std::optional<double> certified_radius;
  std::string text;  // the paragraph
};

inline constexpr std::size_t kAnswerBeams = 3;

// The answer for `explanation` (a step of `trace`). `names` names the beams. The nearest flip is
// the confirmed crossing closest to its beam's recorded value (smallest |threshold - value|;
// ties: the lower beam, then lowering first).
DecisionAnswer answer_decision(const EpisodeTrace& trace, const StepExplanation& explanation,
                               const InputNames& names,
                               std::optional<double> certified_radius = std::nullopt);

// The names a trace's inputs get: LiDAR beams with directions for a forest episode, x0, x1, ...
// for recorded observations of another environment.
InputNames trace_input_names(const EpisodeTrace& trace);

// The why document's "answer" object: every field above and the text.
nlohmann::ordered_json answer_json(const DecisionAnswer& answer);

// How the paragraph writes numbers: 3 significant digits ("0.213", "1.6e+13", "+inf"), distances
// with 2 decimals and " m".
std::string answer_number(double v);
std::string answer_metres(double metres);

struct PpoAttribution;

// The answer for a PPO decision: the action and its logit margin over the runner-up (both from
// the attribution's double-precision margin), and the beams with the largest Integrated Gradients
// and sampled Shapley values (the same arrays as the tables), with IG's completeness error.
struct PpoAnswer {
  std::uint32_t step = 0;
  int action_id = 0, runner_up_id = 0;
  std::string action_label, runner_up_label;
  double margin = 0;                            // F(x)
  std::vector<AnswerBeam> top_ig, top_shapley;  // `shapley` holds each one's value
  double completeness_error = 0, tolerance = 0;
  int ig_points = 0;
  bool has_shapley = false;
  std::string text;
};

// `step` of a trace (any policy: for a TPG trace, what the PPO model would do on its
// observation), with the attribution of that observation.
PpoAnswer ppo_answer(const EpisodeTrace& trace, std::size_t step, const PpoAttribution& attribution,
                     const InputNames& names);
nlohmann::ordered_json ppo_answer_json(const PpoAnswer& answer);

}  // namespace tpgx::explain
