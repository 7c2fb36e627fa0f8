#include "explain/ppo_attribution.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/util/rng.hpp"
#include "explain/answer.hpp"
#include "explain/json_values.hpp"

namespace tpgx::explain {

const char* const kPpoAttributedQuantity =
    "F(x) = l_a(x) - max over the other actions j of l_j(x): the chosen action a's logit margin "
    "over the runner-up, from the model's policy network (float32 weights evaluated in double); "
    "a beam removed from a coalition, and the Integrated Gradients baseline, is 1.0 (nothing in "
    "range). F > 0: a is still the greedy action.";

namespace {

using ojson = nlohmann::ordered_json;

// The best action other than `action` in one column of logits (first on ties, as argmax).
template <class T>
int best_other(const T* z, int count, int action) {
  int best = -1;
  for (int j = 0; j < count; ++j)
    if (j != action && (best < 0 || z[j] > z[best])) best = j;
  return best;
}

ojson doubles_json(const std::vector<double>& v) {
  ojson a = ojson::array();
  for (double x : v) a.push_back(json_double<ojson>(x));
  return a;
}

}  // namespace

PpoPolicyProbe::PpoPolicyProbe(const ppo::PpoModel& model)
    : policy_(model.policy),
      exact_(model.policy.sizes(), model.policy.activation()),
      scale_(model.observation_scale()) {
  for (std::size_t i = 0; i < policy_.parameter_count(); ++i)
    exact_.parameters()[i] = static_cast<double>(policy_.parameters()[i]);
  input_f_.resize(static_cast<std::size_t>(policy_.inputs()));
  logits_.resize(static_cast<std::size_t>(policy_.outputs()));
}

int PpoPolicyProbe::greedy_action(const double* observation) {
  ppo::network_input(observation, policy_.inputs(), scale_, input_f_.data());
  const float* z = policy_.forward(input_f_.data(), 1);
  std::copy(z, z + policy_.outputs(), logits_.begin());
  int best = 0;
  for (int a = 1; a < policy_.outputs(); ++a)
    if (z[a] > z[best]) best = a;
  return best;
}

void PpoPolicyProbe::margins(const double* observations, int n, int action, double* out,
                             int* runner_up) {
  const std::size_t size = static_cast<std::size_t>(inputs()) * static_cast<std::size_t>(n);
  input_d_.resize(size);
  for (std::size_t i = 0; i < size; ++i) input_d_[i] = observations[i] * scale_;
  const double* z = exact_.forward(input_d_.data(), n);
  const int k = actions();
  for (int c = 0; c < n; ++c) {
    const double* column = z + static_cast<std::size_t>(c) * k;
    const int j = best_other(column, k, action);
    out[c] = column[action] - column[j];
    if (c == 0 && runner_up) *runner_up = j;
  }
}

void PpoPolicyProbe::margin_gradients(const double* observations, int n, int action,
                                      double* margins, double* gradients) {
  const std::size_t in = static_cast<std::size_t>(inputs()),
                    k = static_cast<std::size_t>(actions());
  input_d_.resize(in * static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < input_d_.size(); ++i) input_d_[i] = observations[i] * scale_;
  const double* z = exact_.forward(input_d_.data(), n);
  grad_out_.assign(k * static_cast<std::size_t>(n), 0.0);
  for (int c = 0; c < n; ++c) {
    const double* column = z + static_cast<std::size_t>(c) * k;
    const int j = best_other(column, actions(), action);
    margins[c] = column[action] - column[j];
    // dF/dlogits: +1 for the chosen action, -1 for the runner-up where the point lies.
    grad_out_[static_cast<std::size_t>(c) * k + static_cast<std::size_t>(action)] = 1.0;
    grad_out_[static_cast<std::size_t>(c) * k + static_cast<std::size_t>(j)] = -1.0;
  }
  exact_.input_gradient(grad_out_.data(), gradients);
  // The network reads observation * scale: the chain rule gives the factor back.
  if (scale_ != 1.0)
    for (std::size_t i = 0; i < in * static_cast<std::size_t>(n); ++i) gradients[i] *= scale_;
}

double PpoPolicyProbe::margin_gradient(const double* observation, int action, double* gradient) {
  double margin = 0;
  margin_gradients(observation, 1, action, &margin, gradient);
  return margin;
}

void PpoPolicyProbe::forward_along(const double* input, const double* direction, double lookahead) {
  const int layers = exact_.layers();
  z_.resize(static_cast<std::size_t>(layers));
  dz_.resize(z_.size());
  active_.resize(z_.size());
  const double* p = exact_.parameters();
  std::vector<double> h(input, input + exact_.inputs()), dh(direction, direction + exact_.inputs());
  for (int l = 0; l < layers; ++l) {
    const int in = exact_.sizes()[static_cast<std::size_t>(l)];
    const int out = exact_.sizes()[static_cast<std::size_t>(l) + 1];
    const double* w = p + exact_.weight_offset(l);
    const double* bias = p + exact_.bias_offset(l);
    auto& z = z_[static_cast<std::size_t>(l)];
    auto& dz = dz_[static_cast<std::size_t>(l)];
    z.assign(bias, bias + out);
    dz.assign(static_cast<std::size_t>(out), 0.0);
    for (int i = 0; i < in; ++i) {
      const double hi = h[static_cast<std::size_t>(i)], dhi = dh[static_cast<std::size_t>(i)];
      const double* column = w + static_cast<std::size_t>(i) * static_cast<std::size_t>(out);
      for (int o = 0; o < out; ++o) {
        z[static_cast<std::size_t>(o)] += column[o] * hi;
        dz[static_cast<std::size_t>(o)] += column[o] * dhi;
      }
    }
    if (l == layers - 1) break;  // the output is linear
    // ReLU, the pattern just to the right of the point: on when positive `lookahead` further
    // along the line, or at 0 and rising. At a breakpoint the unit that crosses there has z
    // within rounding of 0, on either side: the lookahead gives it the state it takes after
    // the crossing, so that the deeper layers' slopes (and the next breakpoint) are the
    // region's own.
    auto& on = active_[static_cast<std::size_t>(l)];
    on.resize(static_cast<std::size_t>(out));
    h.resize(static_cast<std::size_t>(out));
    dh.resize(static_cast<std::size_t>(out));
    for (std::size_t o = 0; o < static_cast<std::size_t>(out); ++o) {
      const double ahead = z[o] + lookahead * dz[o];
      on[o] = ahead > 0 || (ahead == 0 && dz[o] > 0);
      h[o] = on[o] ? z[o] : 0.0;
      dh[o] = on[o] ? dz[o] : 0.0;
    }
  }
}

void PpoPolicyProbe::gradient_at(int action, int runner_up, double* gradient) {
  const int layers = exact_.layers();
  const double* p = exact_.parameters();
  std::vector<double> g(static_cast<std::size_t>(exact_.outputs()), 0.0);
  g[static_cast<std::size_t>(action)] = 1.0;
  g[static_cast<std::size_t>(runner_up)] = -1.0;
  for (int l = layers - 1; l >= 0; --l) {
    const int in = exact_.sizes()[static_cast<std::size_t>(l)];
    const int out = exact_.sizes()[static_cast<std::size_t>(l) + 1];
    if (l < layers - 1)
      for (std::size_t o = 0; o < static_cast<std::size_t>(out); ++o)
        if (!active_[static_cast<std::size_t>(l)][o]) g[o] = 0.0;
    const double* w = p + exact_.weight_offset(l);
    std::vector<double> prev(static_cast<std::size_t>(in), 0.0);
    for (int i = 0; i < in; ++i) {
      const double* column = w + static_cast<std::size_t>(i) * static_cast<std::size_t>(out);
      double sum = 0;
      for (int o = 0; o < out; ++o) sum += column[o] * g[static_cast<std::size_t>(o)];
      prev[static_cast<std::size_t>(i)] = sum;
    }
    g = std::move(prev);
  }
  for (std::size_t i = 0; i < g.size(); ++i) gradient[i] = g[i] * scale_;
}

bool PpoPolicyProbe::exact_path_integral(const double* x, double baseline, int action,
                                         double* integral, int& regions) {
  if (exact_.activation() != ppo::Activation::Relu) return false;
  const std::size_t n = static_cast<std::size_t>(inputs());
  std::vector<double> direction(n), point(n), gradient(n);
  for (std::size_t i = 0; i < n; ++i) direction[i] = (x[i] - baseline) * scale_;
  std::fill(integral, integral + n, 0.0);
  constexpr double kMinStep = 1e-13;  // closer breakpoints are one (rounding of the crossings)
  regions = 0;
  double t = 0;
  while (t < 1) {
    if (++regions > 100000) return false;
    for (std::size_t i = 0; i < n; ++i) point[i] = (baseline + t * (x[i] - baseline)) * scale_;
    forward_along(point.data(), direction.data(), kMinStep);
    // The next point where a unit's pre-activation or the runner-up's lead changes sign.
    double next = 1;
    const auto consider = [&](double value, double slope) {
      if (slope == 0) return;
      const double crossing = t - value / slope;
      if (crossing > t + kMinStep && crossing < next) next = crossing;
    };
    for (std::size_t l = 0; l + 1 < z_.size(); ++l)
      for (std::size_t o = 0; o < z_[l].size(); ++o) consider(z_[l][o], dz_[l][o]);
    const std::vector<double>& logit = z_.back();
    const std::vector<double>& slope = dz_.back();
    int runner = -1;
    for (int j = 0; j < actions(); ++j) {
      if (j == action) continue;
      const auto uj = static_cast<std::size_t>(j);
      const auto ahead = [&](std::size_t k) { return logit[k] + kMinStep * slope[k]; };
      if (runner < 0 || ahead(uj) > ahead(static_cast<std::size_t>(runner)) ||
          (ahead(uj) == ahead(static_cast<std::size_t>(runner)) &&
           slope[uj] > slope[static_cast<std::size_t>(runner)]))
        runner = j;
    }
    for (int j = 0; j < actions(); ++j)
      if (j != action && j != runner)
        consider(logit[static_cast<std::size_t>(j)] - logit[static_cast<std::size_t>(runner)],
                 slope[static_cast<std::size_t>(j)] - slope[static_cast<std::size_t>(runner)]);
    // The gradient inside the region: at its middle, with that point's own pattern.
    const double middle = (t + next) / 2;
    for (std::size_t i = 0; i < n; ++i) point[i] = (baseline + middle * (x[i] - baseline)) * scale_;
    forward_along(point.data(), direction.data(), 0.0);
    const std::vector<double>& mid_logit = z_.back();
    int mid_runner = -1;
    for (int j = 0; j < actions(); ++j)
      if (j != action && (mid_runner < 0 || mid_logit[static_cast<std::size_t>(j)] >
                                                mid_logit[static_cast<std::size_t>(mid_runner)]))
        mid_runner = j;
    gradient_at(action, mid_runner, gradient.data());
    for (std::size_t i = 0; i < n; ++i) integral[i] += (next - t) * gradient[i];
    t = next;
  }
  return true;
}

PpoAttribution attribute_ppo(PpoPolicyProbe& probe, const double* observation,
                             const PpoAttributionOptions& o, std::uint64_t stream) {
  const int n = probe.inputs();
  const auto un = static_cast<std::size_t>(n);
  PpoAttribution a;
  a.action = probe.greedy_action(observation);
  std::vector<double> ends(2 * un);
  std::copy(observation, observation + n, ends.begin());
  std::fill(ends.begin() + n, ends.end(), o.baseline);
  double end_values[2];
  probe.margins(ends.data(), 2, a.action, end_values, &a.runner_up);
  a.value = end_values[0];
  a.value_baseline = end_values[1];
  const double change = a.value - a.value_baseline;

  a.ig_tolerance = o.ig_relative_tolerance * std::max(std::abs(change), 1e-3);
  // Integrated Gradients, exactly for a ReLU network: IG_i = d_i * integral of dF/dx_i.
  std::vector<double> integral(un);
  if (o.exact_regions &&
      probe.exact_path_integral(observation, o.baseline, a.action, integral.data(), a.ig_regions)) {
    a.ig_exact = true;
    a.integrated_gradients.assign(un, 0.0);
    double sum = 0;
    for (std::size_t i = 0; i < un; ++i) {
      a.integrated_gradients[i] = (observation[i] - o.baseline) * integral[i];
      sum += a.integrated_gradients[i];
    }
    a.ig_completeness_error = sum - change;
    a.ig_within_tolerance = std::abs(a.ig_completeness_error) <= a.ig_tolerance;
  }
  // Otherwise the midpoint rule: IG_i = d_i * mean over t of dF/dx_i(b + t d).
  std::vector<double> points, margins, gradients;
  for (int m = std::max(o.ig_min_points, 1); !a.ig_exact; m *= 2) {
    points.resize(un * static_cast<std::size_t>(m));
    for (int k = 0; k < m; ++k) {
      const double t = (k + 0.5) / m;
      for (int i = 0; i < n; ++i)
        points[static_cast<std::size_t>(k) * un + static_cast<std::size_t>(i)] =
            o.baseline + t * (observation[i] - o.baseline);
    }
    margins.resize(static_cast<std::size_t>(m));
    gradients.resize(points.size());
    probe.margin_gradients(points.data(), m, a.action, margins.data(), gradients.data());
    a.integrated_gradients.assign(un, 0.0);
    for (int k = 0; k < m; ++k)
      for (std::size_t i = 0; i < un; ++i)
        a.integrated_gradients[i] += gradients[static_cast<std::size_t>(k) * un + i];
    double sum = 0;
    for (std::size_t i = 0; i < un; ++i) {
      a.integrated_gradients[i] *= (observation[i] - o.baseline) / m;
      sum += a.integrated_gradients[i];
    }
    a.ig_points = m;
    a.ig_completeness_error = sum - change;
    a.ig_within_tolerance = std::abs(a.ig_completeness_error) <= a.ig_tolerance;
    if (a.ig_within_tolerance || m * 2 > o.ig_max_points) break;
  }

  if (!o.shapley) return a;
  // Sampled Shapley values: players are the beams not at the baseline.
  a.has_shapley = true;
  a.shapley.assign(un, 0.0);
  a.shapley_stderr.assign(un, 0.0);
  std::vector<int> players;
  for (int i = 0; i < n; ++i)
    if (observation[i] != o.baseline) players.push_back(i);
  a.players = players.size();
  if (players.empty()) return a;
  const std::size_t np = players.size();
  const int pairs = std::max(1, o.shapley_permutations / 2);
  a.permutations = 2 * pairs;
  a.sampling_seed = hash_seq({o.seed, stream, 0x5A4B1EULL});
  Rng rng(a.sampling_seed);
  std::vector<double> sum(np, 0), pair_sum(np, 0), pair_sq(np, 0);
  std::vector<std::size_t> order(np);
  std::vector<double> chain(un * (np + 1)), values(np + 1), first(np);
  for (int p = 0; p < 2 * pairs; ++p) {
    if (p % 2 == 0) {
      std::iota(order.begin(), order.end(), 0);
      for (std::size_t i = np - 1; i > 0; --i) std::swap(order[i], order[rng.below(i + 1)]);
    } else {
      std::reverse(order.begin(), order.end());  // the antithetic order
    }
    // Column k: the first k players of the order restored to their recorded values.
    std::copy(observation, observation + n, chain.begin());
    for (int i : players) chain[static_cast<std::size_t>(i)] = o.baseline;
    for (std::size_t k = 0; k < np; ++k) {
      std::copy(chain.begin() + static_cast<std::ptrdiff_t>(k * un),
                chain.begin() + static_cast<std::ptrdiff_t>((k + 1) * un),
                chain.begin() + static_cast<std::ptrdiff_t>((k + 1) * un));
      const auto beam = static_cast<std::size_t>(players[order[k]]);
      chain[(k + 1) * un + beam] = observation[beam];
    }
    probe.margins(chain.data(), static_cast<int>(np + 1), a.action, values.data());
    for (std::size_t k = 0; k < np; ++k) {
      const double contribution = values[k + 1] - values[k];
      const std::size_t player = order[k];
      sum[player] += contribution;
      if (p % 2 == 0) {
        first[player] = contribution;
      } else {
        const double pair_mean = (first[player] + contribution) / 2;
        pair_sum[player] += pair_mean;
        pair_sq[player] += pair_mean * pair_mean;
      }
    }
  }
  for (std::size_t k = 0; k < np; ++k) {
    const auto beam = static_cast<std::size_t>(players[k]);
    a.shapley[beam] = sum[k] / a.permutations;
    if (pairs > 1) {
      const double mean = pair_sum[k] / pairs;
      const double var = std::max(0.0, (pair_sq[k] - pairs * mean * mean) / (pairs - 1));
      a.shapley_stderr[beam] = std::sqrt(var / pairs);
    }
  }
  return a;
}

nlohmann::ordered_json ppo_attribution_json(const PpoAttribution& a) {
  ojson j;
  j["quantity"] = kPpoAttributedQuantity;
  j["action"] = a.action;
  j["runner_up"] = a.runner_up;
  j["value"] = json_double<ojson>(a.value);
  j["value_baseline"] = json_double<ojson>(a.value_baseline);
  double ig_sum = 0;
  for (double v : a.integrated_gradients) ig_sum += v;
  j["integrated_gradients"] =
      ojson{{"method", a.ig_exact ? "exact: the path's linear regions, exact input gradients"
                                  : "midpoint rule, exact input gradients"},
            {"regions", a.ig_regions},
            {"points", a.ig_points},
            {"sum", json_double<ojson>(ig_sum)},
            {"completeness_error", json_double<ojson>(a.ig_completeness_error)},
            {"tolerance", json_double<ojson>(a.ig_tolerance)},
            {"within_tolerance", a.ig_within_tolerance},
            {"values", doubles_json(a.integrated_gradients)}};
  if (a.has_shapley) {
    double sum = 0;
    for (double v : a.shapley) sum += v;
    j["shapley"] = ojson{{"method", "antithetic permutation sampling"},
                         {"permutations", a.permutations},
                         {"sampling_seed", a.sampling_seed},
                         {"players", a.players},
                         {"sum", json_double<ojson>(sum)},
                         {"values", doubles_json(a.shapley)},
                         {"standard_errors", doubles_json(a.shapley_stderr)}};
  } else {
    j["shapley"] = nullptr;
  }
  return j;
}

std::vector<PpoFragileStep> ppo_fragile_steps(const EpisodeTrace& trace, std::size_t count) {
  std::vector<PpoFragileStep> all;
  if (trace.policy != TracePolicy::kPpo) return all;
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    const auto z = trace.step_logits(i);
    const int a = trace.steps[i].action_id;
    const int j = best_other(z.data(), static_cast<int>(z.size()), a);
    if (j < 0) continue;
    all.push_back({static_cast<std::uint32_t>(i),
                   static_cast<double>(z[static_cast<std::size_t>(a)]) -
                       static_cast<double>(z[static_cast<std::size_t>(j)]),
                   a, trace.steps[i].action_label});
  }
  std::stable_sort(all.begin(), all.end(), [](const PpoFragileStep& x, const PpoFragileStep& y) {
    return x.margin < y.margin;
  });
  if (all.size() > count) all.resize(count);
  return all;
}

nlohmann::ordered_json ppo_why_to_json(const EpisodeTrace& trace, std::size_t step,
                                       const PpoAttribution& attribution, const PpoAnswer& answer,
                                       const std::vector<PpoFragileStep>& fragile) {
  const TraceStep& s = trace.steps[step];
  ojson j = document_header("tpg-explain-why", 1, trace.agent_hash);
  j["policy"] = "ppo";
  j["seed"] = trace.seed;
  j["step"] = step;
  j["state"] = uav_state_json(s.time, s.x, s.y, s.vx, s.vy);
  j["action"] = ojson{{"id", s.action_id}, {"label", s.action_label}};
  j["answer"] = ppo_answer_json(answer);
  ojson logits = ojson::array();
  for (float v : trace.step_logits(step)) logits.push_back(json_double<ojson>(v));
  j["logits"] = std::move(logits);
  const auto observation = trace.observation(step);
  ojson beams = ojson::array();
  const InputNames names = trace_input_names(trace);
  for (std::size_t b = 0; b < observation.size(); ++b)
    beams.push_back(ojson{{"beam", b},
                          {"name", names.label(b)},
                          {"value", json_double<ojson>(observation[b])},
                          {"distance", json_double<ojson>(trace.distance(step)[b])}});
  j["beams"] = std::move(beams);
  j["attribution"] = ppo_attribution_json(attribution);
  ojson frag = ojson::array();
  for (const PpoFragileStep& f : fragile)
    frag.push_back(ojson{{"step", f.step},
                         {"margin", json_double<ojson>(f.margin)},
                         {"action", f.action_id},
                         {"action_label", f.action_label}});
  j["fragile_steps"] = std::move(frag);
  return j;
}

}  // namespace tpgx::explain
