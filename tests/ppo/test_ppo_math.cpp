// The numerical pieces against finite differences and hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/ppo/gae.hpp"
#include "core/ppo/loss.hpp"
#include "core/ppo/mlp.hpp"
#include "core/ppo/optimizer.hpp"
#include "core/util/rng.hpp"

namespace tpgx::ppo {
namespace {

struct Batch {
  int n = 0;
  std::vector<double> obs, old_log_prob, advantages, returns;
  std::vector<int> actions;
};

struct Coefs {
  double clip = 0.2, ent = 0.01, vf = 0.5;
};

// The full PPO loss (policy + entropy + value) and, when asked, its gradient per network.
double full_loss(Mlp<double>& pi, Mlp<double>& vf, const Batch& b, const Coefs& k,
                 std::vector<double>* g_pi, std::vector<double>* g_vf) {
  const double* z = pi.forward(b.obs.data(), b.n);
  std::vector<double> dz(static_cast<std::size_t>(pi.outputs()) * b.n);
  const PolicyLossStats s =
      policy_loss(z, pi.outputs(), b.n, b.actions.data(), b.old_log_prob.data(),
                  b.advantages.data(), k.clip, k.ent, dz.data());
  const double* v = vf.forward(b.obs.data(), b.n);
  std::vector<double> dv(static_cast<std::size_t>(b.n));
  const double mse = value_loss(v, b.returns.data(), b.n, k.vf, dv.data());
  if (g_pi) {
    g_pi->resize(pi.parameter_count());
    pi.backward(dz.data(), g_pi->data());
  }
  if (g_vf) {
    g_vf->resize(vf.parameter_count());
    vf.backward(dv.data(), g_vf->data());
  }
  return s.loss + k.vf * mse;
}

// Random networks and a batch whose ratios lie on both sides of the clip range, away from its
// kinks (a central difference across a kink is meaningless).
Batch random_batch(Mlp<double>& pi, Mlp<double>& vf, int n, Rng& rng, double clip) {
  Batch b;
  b.n = n;
  for (auto* net : {&pi, &vf})
    for (int l = 0; l < net->layers(); ++l) {  // O(1) activations at any width
      const double s = 1.5 / std::sqrt(net->sizes()[l]);
      for (std::size_t i = net->weight_offset(l); i < net->bias_offset(l) + net->sizes()[l + 1];
           ++i)
        net->parameters()[i] = rng.uniform(-s, s);
    }
  b.obs.resize(static_cast<std::size_t>(pi.inputs()) * n);
  for (double& x : b.obs) x = rng.uniform01();
  const double* z = pi.forward(b.obs.data(), n);
  std::vector<double> lp(static_cast<std::size_t>(pi.outputs()));
  for (int i = 0; i < n; ++i) {
    log_softmax(z + static_cast<std::size_t>(i) * pi.outputs(), pi.outputs(), lp.data());
    const int a = static_cast<int>(rng.below(static_cast<std::uint64_t>(pi.outputs())));
    double shift;
    do shift = rng.uniform(-0.5, 0.5);
    while (std::abs(std::exp(shift) - (1 - clip)) < 0.02 ||
           std::abs(std::exp(shift) - (1 + clip)) < 0.02);
    b.actions.push_back(a);
    b.old_log_prob.push_back(lp[a] - shift);  // ratio = exp(shift)
    b.advantages.push_back(rng.uniform(-2, 2));
    b.returns.push_back(rng.uniform(-3, 3));
  }
  return b;
}

// Checks every `stride`-th parameter of both networks.
void expect_gradients_match(Activation activation, std::vector<int> pi_sizes,
                            std::vector<int> vf_sizes, Coefs k, std::size_t stride = 1) {
  Rng rng(42);
  Mlp<double> pi(pi_sizes, activation), vf(vf_sizes, activation);
  const Batch b = random_batch(pi, vf, 9, rng, k.clip);
  std::vector<double> g_pi, g_vf;
  full_loss(pi, vf, b, k, &g_pi, &g_vf);
  int clipped = 0;
  for (int i = 0; i < b.n; ++i) {
    const double* z = pi.forward(b.obs.data(), b.n);
    std::vector<double> lp(static_cast<std::size_t>(pi.outputs()));
    log_softmax(z + static_cast<std::size_t>(i) * pi.outputs(), pi.outputs(), lp.data());
    const double r = std::exp(lp[b.actions[i]] - b.old_log_prob[i]);
    clipped += r < 1 - k.clip || r > 1 + k.clip;
  }
  ASSERT_GT(clipped, 0) << "the batch should exercise the clipped branch";
  ASSERT_LT(clipped, b.n) << "and the unclipped one";
  const double h = 1e-6;
  for (auto [net, grad] : {std::pair{&pi, &g_pi}, std::pair{&vf, &g_vf}}) {
    for (std::size_t i = 0; i < net->parameter_count(); i += stride) {
      double& p = net->parameters()[i];
      const double saved = p;
      p = saved + h;
      const double up = full_loss(pi, vf, b, k, nullptr, nullptr);
      p = saved - h;
      const double down = full_loss(pi, vf, b, k, nullptr, nullptr);
      p = saved;
      const double numeric = (up - down) / (2 * h);
      EXPECT_NEAR((*grad)[i], numeric, 1e-7 + 1e-5 * std::abs(numeric))
          << (net == &pi ? "policy" : "value") << " parameter " << i;
    }
  }
}

TEST(PpoGradient, FullLossMatchesFiniteDifferencesRelu) {
  expect_gradients_match(Activation::Relu, {7, 6, 5, 4}, {7, 5, 6, 1}, {0.2, 0.01, 0.5});
}

TEST(PpoGradient, FullLossMatchesFiniteDifferencesTanh) {
  expect_gradients_match(Activation::Tanh, {5, 8, 3}, {5, 4, 1}, {0.3, 0.05, 0.7});
}

TEST(PpoGradient, StudySizedNetworksMatchFiniteDifferences) {
  expect_gradients_match(Activation::Relu, {72, 64, 64, 40}, {72, 64, 64, 1}, {0.2, 0.0, 0.5}, 13);
}

TEST(PpoGradient, EntropyTermAloneMatchesItsDefinition) {
  // With zero advantages only the entropy term moves: d(-c H)/dz = c p (log p + H) / n.
  const std::vector<double> z{0.3, -1.2, 2.0};
  const int action = 1;
  const double old = -1.0, adv = 0.0;
  std::vector<double> g(3);
  const PolicyLossStats s = policy_loss(z.data(), 3, 1, &action, &old, &adv, 0.2, 0.5, g.data());
  std::vector<double> lp(3);
  log_softmax(z.data(), 3, lp.data());
  double h = 0;
  for (double l : lp) h -= std::exp(l) * l;
  EXPECT_NEAR(s.entropy, h, 1e-14);
  EXPECT_NEAR(s.loss, -0.5 * h, 1e-14);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(g[j], 0.5 * std::exp(lp[j]) * (lp[j] + h), 1e-14);
}

TEST(PpoLoss, ClippedSurrogateByHand) {
  // Two samples, one action each of 2: ratios 1.5 (A > 0: clipped to 1.2) and 0.5 (A > 0: kept).
  const std::vector<double> z{0.0, 0.0, 0.0, 0.0};  // p = 0.5, log p = log 0.5
  const std::vector<int> a{0, 1};
  const double l = std::log(0.5);
  const std::vector<double> old{l - std::log(1.5), l - std::log(0.5)}, adv{2.0, 1.0};
  std::vector<double> g(4);
  const PolicyLossStats s =
      policy_loss(z.data(), 2, 2, a.data(), old.data(), adv.data(), 0.2, 0.0, g.data());
  EXPECT_NEAR(s.loss, -(2.0 * 1.2 + 1.0 * 0.5) / 2, 1e-12);
  EXPECT_NEAR(s.clip_fraction, 1.0, 1e-12);
  // Sample 0 is on the flat clipped branch; sample 1: dL/dz = -A r (onehot - p) / n.
  EXPECT_EQ(g[0], 0.0);
  EXPECT_EQ(g[1], 0.0);
  EXPECT_NEAR(g[2], -1.0 * 0.5 * (0 - 0.5) / 2, 1e-12);
  EXPECT_NEAR(g[3], -1.0 * 0.5 * (1 - 0.5) / 2, 1e-12);
}

TEST(PpoLoss, ValueLossIsMseWithoutOneHalf) {
  const std::vector<double> v{1.0, 2.0}, r{0.0, 4.0};
  std::vector<double> g(2);
  EXPECT_DOUBLE_EQ(value_loss(v.data(), r.data(), 2, 0.5, g.data()), (1.0 + 4.0) / 2);
  EXPECT_DOUBLE_EQ(g[0], 0.5 * 2 * 1.0 / 2);
  EXPECT_DOUBLE_EQ(g[1], 0.5 * 2 * -2.0 / 2);
}

TEST(PpoLoss, AdvantageNormalisationUsesNMinusOne) {
  std::vector<double> a{1, 2, 3, 6};
  normalise_advantages(a.data(), 4);
  const double mean = 3, sd = std::sqrt((4.0 + 1 + 0 + 9) / 3);
  EXPECT_NEAR(a[0], (1 - mean) / (sd + 1e-8), 1e-12);
  EXPECT_NEAR(a[3], (6 - mean) / (sd + 1e-8), 1e-12);
  std::vector<double> one{5};
  normalise_advantages(one.data(), 1);
  EXPECT_EQ(one[0], 5);  // SB3 leaves a batch of one alone
}

TEST(PpoOptimizer, AdamTwoStepsByHand) {
  Adam<double> adam(2, {0.1, 0.9, 0.999, 1e-5});
  std::vector<double> p{1.0, -2.0};
  const std::vector<double> g1{0.5, -1.0}, g2{0.1, 0.2};
  adam.step(p.data(), g1.data());
  // m = 0.1 g, v = 0.001 g^2, step size 0.1 / 0.1, sqrt(v / 0.001) = |g|.
  EXPECT_NEAR(p[0], 1.0 - 0.05 / (0.5 + 1e-5), 1e-15);
  EXPECT_NEAR(p[1], -2.0 + 0.1 / (1.0 + 1e-5), 1e-15);
  const double p0 = p[0], p1 = p[1];
  adam.step(p.data(), g2.data());
  const double m0 = 0.9 * 0.05 + 0.1 * 0.1, m1 = 0.9 * -0.1 + 0.1 * 0.2;
  const double v0 = 0.999 * 0.00025 + 0.001 * 0.01, v1 = 0.999 * 0.001 + 0.001 * 0.04;
  const double bc1 = 1 - 0.81, bc2 = 1 - 0.998001;
  EXPECT_NEAR(p[0], p0 - 0.1 / bc1 * m0 / (std::sqrt(v0) / std::sqrt(bc2) + 1e-5), 1e-14);
  EXPECT_NEAR(p[1], p1 - 0.1 / bc1 * m1 / (std::sqrt(v1) / std::sqrt(bc2) + 1e-5), 1e-14);
  EXPECT_EQ(adam.steps, 2);
}

TEST(PpoOptimizer, GlobalNormClipping) {
  // Two "networks" [3] and [4]: global norm 5, clipped to 0.5.
  std::vector<double> a{3.0}, b{4.0};
  const double total = squared_norm(a.data(), 1) + squared_norm(b.data(), 1);
  EXPECT_DOUBLE_EQ(total, 25.0);
  const double coef = clip_coefficient(total, 0.5);
  EXPECT_DOUBLE_EQ(coef, 0.5 / (5.0 + 1e-6));
  scale(a.data(), 1, coef);
  scale(b.data(), 1, coef);
  EXPECT_NEAR(std::hypot(a[0], b[0]), 0.5, 1e-6);
  EXPECT_NEAR(a[0] / b[0], 0.75, 1e-15);        // the direction is kept
  EXPECT_EQ(clip_coefficient(0.09, 0.5), 1.0);  // norm 0.3 < 0.5: untouched
}

TEST(PpoGae, HandComputedWithTruncationAndTermination) {
  // Environment 0 is truncated after step 1 (its bootstrap is in the reward), environment 1
  // terminates at its last step (its last value must be ignored).
  const std::vector<double> rewards{1, 2, 3, -1, 0.5, 4}, values{0.5, 1.0, 1.5, 0, 0.2, 0.3};
  const std::vector<std::uint8_t> done{0, 1, 0, 0, 0, 1};
  const std::vector<double> last{2.0, 10.0};
  std::vector<double> adv(6), ret(6);
  compute_gae({2, 3, rewards.data(), values.data(), done.data(), last.data()}, 0.9, 0.8, adv.data(),
              ret.data());
  const std::vector<double> expected{2.12, 1.0, 3.3, 1.50848, 3.234, 3.7};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(adv[i], expected[i], 1e-12) << i;
    EXPECT_NEAR(ret[i], expected[i] + values[i], 1e-12) << i;
  }
}

// W W^T (out <= in) or W^T W (out > in) equals gain^2 I; biases are zero.
void expect_orthogonal(const Mlp<float>& net, int layer, double gain) {
  const int in = net.sizes()[layer], out = net.sizes()[layer + 1];
  const float* w = net.parameters() + net.weight_offset(layer);
  auto at = [&](int r, int c) {
    return static_cast<double>(w[static_cast<std::size_t>(c) * out + r]);
  };
  const bool rows = out <= in;
  const int k = rows ? out : in, len = rows ? in : out;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      double dot = 0;
      for (int t = 0; t < len; ++t) dot += rows ? at(i, t) * at(j, t) : at(t, i) * at(t, j);
      EXPECT_NEAR(dot, i == j ? gain * gain : 0.0, 1e-5 * gain * gain + 1e-7)
          << "layer " << layer << " " << i << "," << j;
    }
  for (int r = 0; r < out; ++r) EXPECT_EQ(net.parameters()[net.bias_offset(layer) + r], 0.0f);
}

TEST(PpoInit, OrthogonalWithSb3Gains) {
  Mlp<float> pi({72, 64, 64, 40}, Activation::Relu), tall({3, 8}, Activation::Relu);
  Rng rng(7);
  orthogonal_init(pi, {std::sqrt(2.0), std::sqrt(2.0), 0.01}, rng);
  orthogonal_init(tall, {1.0}, rng);
  expect_orthogonal(pi, 0, std::sqrt(2.0));
  expect_orthogonal(pi, 1, std::sqrt(2.0));
  expect_orthogonal(pi, 2, 0.01);
  expect_orthogonal(tall, 0, 1.0);
}

TEST(PpoMlp, ForwardMatchesByHandAndCountsMultiplyAdds) {
  Mlp<double> net({2, 2, 1}, Activation::Relu);
  // W1 = [[1, -1], [2, 0.5]] (column-major), b1 = [0, -3]; W2 = [1, 2], b2 = 0.25.
  const std::vector<double> p{1, 2, -1, 0.5, 0, -3, 1, 2, 0.25};
  std::copy(p.begin(), p.end(), net.parameters());
  const std::vector<double> x{1.0, 2.0};
  // h = relu([1 - 2, 2 + 1 - 3]) = [0, 0]; out = 0.25. With x = (3, 1): h = [2, 3.5], out = 9.25.
  EXPECT_DOUBLE_EQ(net.forward(x.data(), 1)[0], 0.25);
  const std::vector<double> x2{3.0, 1.0};
  EXPECT_DOUBLE_EQ(net.forward(x2.data(), 1)[0], 9.25);
  EXPECT_EQ(net.multiply_adds(), 6u);
  EXPECT_EQ(Mlp<float>({72, 64, 64, 40}, Activation::Relu).multiply_adds(),
            72u * 64 + 64 * 64 + 64 * 40);
}

}  // namespace
}  // namespace tpgx::ppo
