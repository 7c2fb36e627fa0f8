#pragma once
// Why a PPO policy chose its action (docs/explain.md, "PPO side by side"): the attributed
// quantity is the chosen action's logit margin F(x) = l_a(x) - max_{j != a} l_j(x) over the 72
// beams, with the same baseline as for TPG (every beam at 1.0, "nothing in range"):
// - Integrated Gradients with the exact gradient of F with respect to the input, along the
//   straight line from the baseline. For a ReLU network F is piecewise linear along that line:
//   the integral is computed exactly, region by region between the points where a unit or the
//   runner-up changes (the gradient is constant inside a region); otherwise (tanh) by the
//   midpoint rule with the network's own backward pass (ppo::Mlp::input_gradient), the number of
//   points doubling until the completeness error is within the tolerance. The completeness
//   error sum(IG) - (F(x) - F(baseline)) (Captum's convergence delta) is reported either way;
// - Shapley values by antithetic permutation sampling (each sampled order and its reverse), with
//   beams recorded at the baseline as null players (exactly 0), efficient for every sample.
// The network is the model's float32 policy evaluated in double precision (every float weight is
// a double exactly), so the attribution measures the function, not float rounding; the action
// explained is the model's own greedy float32 action (as `eval` takes it).
#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

#include "core/ppo/mlp.hpp"
#include "core/ppo/model.hpp"
#include "explain/trace.hpp"

namespace tpgx::explain {

// A PPO model's policy as explain/ runs it: the greedy float32 action and the double-precision
// logits, margins and input gradients. One per thread (it holds the networks' workspaces).
class PpoPolicyProbe {
 public:
  explicit PpoPolicyProbe(const ppo::PpoModel& model);

  int inputs() const { return policy_.inputs(); }
  int actions() const { return policy_.outputs(); }
  // The model's own decision (float32 forward, first largest logit), as eval and trace take it.
  int greedy_action(const double* observation);
  // The float32 logits of that decision (actions() values).
  const std::vector<float>& last_logits() const { return logits_; }
  // F(x) for `action` on each of `n` observations (column-major, inputs() x n, observation units),
  // in double; `runner_up` (optional) gets the best other action of the first.
  void margins(const double* observations, int n, int action, double* out,
               int* runner_up = nullptr);
  // F and dF/dx (inputs() values, per observation unit) at one observation.
  double margin_gradient(const double* observation, int action, double* gradient);
  // The same for `n` observations at once (column-major), gradients written column by column.
  void margin_gradients(const double* observations, int n, int action, double* margins,
                        double* gradients);
  // For a ReLU network: the exact integral of dF/dx along baseline + t (x - baseline), t in
  // [0, 1], summed region by region; `regions` gets their number. False (nothing written) for
  // another activation or when the regions do not resolve (then use margin_gradients).
  bool exact_path_integral(const double* x, double baseline, int action, double* integral,
                           int& regions);

 private:
  // One pass of the double network at `input` along `direction`: pre-activations z[l] and
  // their directional derivatives dz[l] under the activation pattern `lookahead` (in units of
  // the direction) to the right of the point.
  void forward_along(const double* input, const double* direction, double lookahead);
  void gradient_at(int action, int runner_up, double* gradient);  // dF/dinput, the pattern set
  std::vector<std::vector<double>> z_, dz_;
  std::vector<std::vector<char>> active_;
  ppo::Mlp<float> policy_;
  ppo::Mlp<double> exact_;
  double scale_;  // network input = observation * scale (ppo::PpoModel::observation_scale)
  std::vector<float> input_f_, logits_;
  std::vector<double> input_d_, grad_out_, grad_in_;
};

struct PpoAttributionOptions {
  double baseline = 1.0;                // every beam's "removed" value: nothing in range
  bool exact_regions = true;            // ReLU networks: integrate region by region, exactly
  int ig_min_points = 32;               // midpoint rule with this many points first ...
  int ig_max_points = 4096;             // ... doubled up to this many
  double ig_relative_tolerance = 1e-3;  // |delta| <= tol * max(|F(x) - F(b)|, 1e-3)
  int shapley_permutations = 200;       // sampled orders (half of them the reverses of the others)
  std::uint64_t seed = 0;               // mixed with the stream of the step
  bool shapley = true;                  // false: Integrated Gradients only
};

struct PpoAttribution {
  int action = 0, runner_up = 0;
  bool ig_exact = false;      // integrated region by region (ReLU), else by the midpoint rule
  int ig_regions = 0;         // the linear regions along the path (exact integration)
  double value = 0;           // F(x)
  double value_baseline = 0;  // F(baseline)
  std::vector<double> integrated_gradients;  // per beam
  int ig_points = 0;                         // midpoint rule points (0 when exact)
  double ig_completeness_error = 0;          // sum(IG) - (F(x) - F(baseline))
  bool ig_within_tolerance = false;
  double ig_tolerance = 0;  // the bound it was held to
  bool has_shapley = false;
  std::vector<double> shapley;         // per beam (0 for beams at the baseline)
  std::vector<double> shapley_stderr;  // standard error of each sampled mean
  std::size_t players = 0;             // beams not at the baseline
  int permutations = 0;
  std::uint64_t sampling_seed = 0;
};

// Explains the probe's greedy action on `observation` (probe.inputs() values).
PpoAttribution attribute_ppo(PpoPolicyProbe& probe, const double* observation,
                             const PpoAttributionOptions& options, std::uint64_t stream);

// The sentence that names the attributed quantity of PPO attributions.
extern const char* const kPpoAttributedQuantity;

// {"action", "runner_up", "value", "value_baseline", "integrated_gradients" {...},
//  "shapley" {...} | null}, exact doubles.
nlohmann::ordered_json ppo_attribution_json(const PpoAttribution& a);

// The steps of a PPO trace with the smallest logit margins (float32 logits as recorded: chosen
// minus the best other), smallest first (ties: earlier step first).
struct PpoFragileStep {
  std::uint32_t step = 0;
  double margin = 0;
  int action_id = 0;
  std::string action_label;
};
std::vector<PpoFragileStep> ppo_fragile_steps(const EpisodeTrace& trace, std::size_t count);

struct PpoAnswer;
// The why document of a PPO trace's step (docs/trace-format.md, "Why document"): "policy": "ppo",
// the logits, the answer, the attribution of every beam.
nlohmann::ordered_json ppo_why_to_json(const EpisodeTrace& trace, std::size_t step,
                                       const PpoAttribution& attribution, const PpoAnswer& answer,
                                       const std::vector<PpoFragileStep>& fragile);

}  // namespace tpgx::explain
