// The C++ PPO against torch itself: tests/ppo/fixtures/torch_reference.json was written by
// scripts/ppo_torch_reference.py (torch 1.13, SB3 2.x's PPO.train() step by step) and holds, for
// two minibatches of the study's networks, every intermediate value in float32 and float64. The
// trainer's own minibatch functions (core/ppo/minibatch.hpp) run on the same inputs here.
//
// Tolerances. float64: 1e-12 relative, or 1e-12 of the array's RMS for entries near zero (torch's
// BLAS sums in another order). float32: kUlps32 units of float32 rounding relative to the entry,
// or to the array's RMS for entries that cancel to near zero (a gradient entry is a sum of 64
// products, so its rounding is of the size of its terms, not of the result).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/ppo/gae.hpp"
#include "core/ppo/minibatch.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::ppo {
namespace {

constexpr double kUlps32 = 16;

const nlohmann::json& reference() {
  static const nlohmann::json j = load_json_file(std::filesystem::path(TPGX_SOURCE_DIR) /
                                                 "tests/ppo/fixtures/torch_reference.json");
  return j;
}

template <class T>
double relative_tolerance() {
  return std::is_same_v<T, float> ? kUlps32 * std::numeric_limits<float>::epsilon() : 1e-12;
}

// The largest error as a multiple of the tolerance (<= 1 passes), reported with the name.
// `scale` replaces the array's RMS as the size of the terms when a result is known to cancel (0:
// use the RMS).
template <class T>
double expect_close(const std::string& name, const std::vector<double>& ours,
                    const std::vector<double>& torch, double scale = 0) {
  EXPECT_EQ(ours.size(), torch.size()) << name;
  if (ours.size() != torch.size() || torch.empty()) return 0;
  double rms = 0;
  for (double t : torch) rms += t * t;
  rms = scale > 0 ? scale : std::sqrt(rms / static_cast<double>(torch.size()));
  const double rel = relative_tolerance<T>();
  double worst = 0;
  std::size_t worst_at = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const double allowed = rel * (std::abs(torch[i]) + rms);
    const double ratio = std::abs(ours[i] - torch[i]) / allowed;
    if (!(ratio <= worst)) {
      worst = ratio;
      worst_at = i;
    }
  }
  if (std::getenv("TPGX_TORCH_REPORT"))
    std::printf("%-40s worst %.3f of the tolerance\n", name.c_str(), worst);
  EXPECT_LE(worst, 1.0) << name << "[" << worst_at << "]: ours " << ours[worst_at] << ", torch "
                        << torch[worst_at] << " (rms " << rms << ")";
  return worst;
}

// Every number of a JSON value, depth first; a layer object gives its weights, then its bias (not
// the keys' alphabetical order).
std::vector<double> numbers(const nlohmann::json& j) {
  std::vector<double> v;
  if (j.is_number()) {
    v.push_back(j.get<double>());
  } else if (j.is_object()) {
    for (const char* key : {"weights", "bias"}) {
      const std::vector<double> part = numbers(j.at(key));
      v.insert(v.end(), part.begin(), part.end());
    }
  } else {
    for (const auto& x : j) {
      const std::vector<double> inner = numbers(x);
      v.insert(v.end(), inner.begin(), inner.end());
    }
  }
  return v;
}

// A network's parameters in our layout (per layer: W column-major, then the bias) from torch's
// (weights row-major, one row per output). The fixture's weights are float32 values (both
// precisions start from them) written as their shortest decimal, so they are read as floats.
template <class T>
void load_layers(const nlohmann::json& layers, Mlp<T>& net) {
  for (int l = 0; l < net.layers(); ++l) {
    const nlohmann::json& layer = layers.at(static_cast<std::size_t>(l));
    const int in = net.sizes()[l], out = net.sizes()[l + 1];
    T* w = net.parameters() + net.weight_offset(l);
    for (int o = 0; o < out; ++o)
      for (int i = 0; i < in; ++i)
        w[o + static_cast<std::size_t>(i) * out] =
            static_cast<T>(layer.at("weights")[o][i].get<float>());
    for (int o = 0; o < out; ++o)
      net.parameters()[net.bias_offset(l) + o] = static_cast<T>(layer.at("bias")[o].get<float>());
  }
}

// torch's layout of an array in our layout: per layer, weights row-major then bias.
template <class T>
std::vector<double> torch_layout(const Mlp<T>& net, const T* flat) {
  std::vector<double> v;
  for (int l = 0; l < net.layers(); ++l) {
    const int in = net.sizes()[l], out = net.sizes()[l + 1];
    const T* w = flat + net.weight_offset(l);
    for (int o = 0; o < out; ++o)
      for (int i = 0; i < in; ++i) v.push_back(w[o + static_cast<std::size_t>(i) * out]);
    for (int o = 0; o < out; ++o) v.push_back(flat[net.bias_offset(l) + o]);
  }
  return v;
}

template <class T>
std::vector<double> doubles(const T* p, std::size_t n) {
  return std::vector<double>(p, p + n);
}

template <class T>
void check_precision(const char* precision) {
  const nlohmann::json& ref = reference();
  const nlohmann::json& cfg = ref.at("config");
  PpoConfig c;
  c.clip_range = cfg.at("clip_range").get<double>();
  c.ent_coef = cfg.at("ent_coef").get<double>();
  c.vf_coef = cfg.at("vf_coef").get<double>();
  c.max_grad_norm = cfg.at("max_grad_norm").get<double>();
  c.normalize_advantage = cfg.at("normalize_advantage").get<bool>();
  const AdamSettings adam{cfg.at("learning_rate").get<double>(), cfg.at("adam_beta1").get<double>(),
                          cfg.at("adam_beta2").get<double>(), cfg.at("adam_eps").get<double>()};
  const auto sizes = [&](const char* net) {
    return ref.at("networks").at(net).at("sizes").get<std::vector<int>>();
  };
  Mlp<T> pi(sizes("policy"), Activation::Relu), vf(sizes("value"), Activation::Relu);
  load_layers(ref.at("networks").at("policy").at("layers"), pi);
  load_layers(ref.at("networks").at("value").at("layers"), vf);
  Adam<T> adam_pi(pi.parameter_count(), adam), adam_vf(vf.parameter_count(), adam);

  double worst = 0;
  const nlohmann::json& steps = ref.at(precision);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const nlohmann::json& mb = ref.at("minibatches")[k];
    const nlohmann::json& expect = steps[k];
    const std::string at = std::string(precision) + " minibatch " + std::to_string(k) + ": ";
    const int n = static_cast<int>(mb.at("actions").size());
    std::vector<T> x;
    for (const auto& row : mb.at("observations"))
      for (const auto& v : row) x.push_back(static_cast<T>(v.get<float>()));
    const std::vector<int> actions = mb.at("actions").get<std::vector<int>>();
    std::vector<T> old_log_prob, advantages, returns;
    // float32 values (the rollout buffer's precision), whatever T is.
    for (double v : numbers(mb.at("old_log_prob")))
      old_log_prob.push_back(static_cast<T>(static_cast<float>(v)));
    for (double v : numbers(mb.at("advantages")))
      advantages.push_back(static_cast<T>(static_cast<float>(v)));
    for (double v : numbers(mb.at("returns")))
      returns.push_back(static_cast<T>(static_cast<float>(v)));

    const T* logits = pi.forward(x.data(), n);
    worst =
        std::max(worst, expect_close<T>(at + "logits",
                                        doubles(logits, static_cast<std::size_t>(n) * pi.outputs()),
                                        numbers(expect.at("logits"))));
    std::vector<T> log_probs(static_cast<std::size_t>(pi.outputs()));
    std::vector<double> chosen;
    for (int i = 0; i < n; ++i) {
      log_softmax(logits + static_cast<std::size_t>(i) * pi.outputs(), pi.outputs(),
                  log_probs.data());
      chosen.push_back(log_probs[static_cast<std::size_t>(actions[i])]);
    }
    worst =
        std::max(worst, expect_close<T>(at + "log_prob", chosen, numbers(expect.at("log_prob"))));
    const T* values = vf.forward(x.data(), n);
    worst =
        std::max(worst, expect_close<T>(at + "values", doubles(values, static_cast<std::size_t>(n)),
                                        numbers(expect.at("values"))));

    std::vector<T> grad_logits(static_cast<std::size_t>(n) * pi.outputs()),
        grad_pi(pi.parameter_count());
    std::vector<T> grad_values(static_cast<std::size_t>(n)), grad_vf(vf.parameter_count());
    const SideGradient gp = policy_gradient<T>(
        pi, {x.data(), actions.data(), old_log_prob.data(), advantages.data(), n}, c,
        grad_logits.data(), grad_pi.data());
    const SideGradient gv =
        value_gradient<T>(vf, {x.data(), returns.data(), n}, c, grad_values.data(), grad_vf.data());
    worst = std::max(worst, expect_close<T>(at + "normalised_advantages",
                                            doubles(advantages.data(), advantages.size()),
                                            numbers(expect.at("normalised_advantages"))));
    const double policy_loss = expect.at("policy_loss").get<double>();
    const double entropy_loss = expect.at("entropy_loss").get<double>();
    const double value_loss = expect.at("value_loss").get<double>();
    // Our policy loss already holds the entropy term; its entropy is the mean entropy. The
    // surrogate is a mean of terms of size 1 (normalised advantages times ratios near 1) that
    // cancel to about 1e-4, so its rounding is measured against 1.
    worst = std::max(worst, expect_close<T>(at + "policy + entropy loss", {gp.policy.loss},
                                            {policy_loss + c.ent_coef * entropy_loss}, 1.0));
    worst = std::max(worst, expect_close<T>(at + "entropy", {gp.policy.entropy}, {-entropy_loss}));
    worst = std::max(worst, expect_close<T>(at + "value_loss", {gv.value_loss}, {value_loss}));
    worst =
        std::max(worst, expect_close<T>(at + "loss", {gp.policy.loss + c.vf_coef * gv.value_loss},
                                        {expect.at("loss").get<double>()}));
    worst = std::max(worst, expect_close<T>(at + "approx_kl", {gp.policy.approx_kl},
                                            {expect.at("approx_kl").get<double>()}));
    EXPECT_EQ(gp.policy.clip_fraction, expect.at("clip_fraction").get<double>()) << at;
    worst =
        std::max(worst, expect_close<T>(at + "policy gradient", torch_layout(pi, grad_pi.data()),
                                        numbers(expect.at("gradients").at("policy"))));
    worst = std::max(worst, expect_close<T>(at + "value gradient", torch_layout(vf, grad_vf.data()),
                                            numbers(expect.at("gradients").at("value"))));
    const double total = gp.squared_norm + gv.squared_norm;
    worst = std::max(worst, expect_close<T>(at + "total norm", {std::sqrt(total)},
                                            {expect.at("total_norm").get<double>()}));
    worst = std::max(
        worst, expect_close<T>(at + "clip coefficient", {clip_coefficient(total, c.max_grad_norm)},
                               {expect.at("clip_coef").get<double>()}));
    apply_gradient(pi, adam_pi, grad_pi.data(), total, c.max_grad_norm);
    apply_gradient(vf, adam_vf, grad_vf.data(), total, c.max_grad_norm);
    worst =
        std::max(worst, expect_close<T>(at + "policy after Adam", torch_layout(pi, pi.parameters()),
                                        numbers(expect.at("parameters_after").at("policy"))));
    worst =
        std::max(worst, expect_close<T>(at + "value after Adam", torch_layout(vf, vf.parameters()),
                                        numbers(expect.at("parameters_after").at("value"))));
  }
  ::testing::Test::RecordProperty(std::string("worst_error_over_tolerance_") + precision,
                                  std::to_string(worst));
  std::printf("%s: worst error %.3f of the tolerance\n", precision, worst);
}

TEST(PpoAgainstTorch, Float32StepsMatchTorchFloat32) { check_precision<float>("float32"); }

TEST(PpoAgainstTorch, Float64StepsMatchTorchFloat64) { check_precision<double>("float64"); }

TEST(PpoAgainstTorch, GaeWithTruncationAndTerminationMidRollout) {
  const nlohmann::json& g = reference().at("gae");
  const std::vector<double> rewards = numbers(g.at("rewards")), values = numbers(g.at("values"));
  const std::vector<double> last = numbers(g.at("last_values"));
  std::vector<std::uint8_t> done;
  for (double d : numbers(g.at("done"))) done.push_back(d != 0);
  std::vector<double> adv(rewards.size()), ret(rewards.size());
  compute_gae({g.at("n_envs").get<int>(), g.at("n_steps").get<int>(), rewards.data(), values.data(),
               done.data(), last.data()},
              g.at("gamma").get<double>(), g.at("gae_lambda").get<double>(), adv.data(),
              ret.data());
  expect_close<double>("advantages", adv, numbers(g.at("advantages")));
  expect_close<double>("returns", ret, numbers(g.at("returns")));
}

}  // namespace
}  // namespace tpgx::ppo
