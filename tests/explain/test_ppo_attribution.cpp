// PPO attribution on the bundled PPO model: the input gradient is the finite-difference one,
// Integrated Gradients meet their stated completeness tolerance at the steps of an episode,
// sampled Shapley values are efficient and leave beams at the baseline at exactly 0, the greedy
// action is eval's, and a PPO trace verifies and round-trips.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/forest/config.hpp"
#include "core/ppo/model.hpp"
#include "core/util/rng.hpp"
#include "explain/ppo_attribution.hpp"
#include "explain/ppo_trace.hpp"
#include "explain/trace_compare.hpp"
#include "explain/trace_json.hpp"

namespace tpgx::explain {
namespace {

namespace fs = std::filesystem;

const ppo::PpoModel& bundled_model() {
  static const ppo::PpoModel model =
      ppo::load_model(fs::path(TPGX_SOURCE_DIR) / "examples/agents/ppo_static50.json");
  return model;
}

forest::ForestConfig static50() {
  return forest::load_forest_config(fs::path(TPGX_SOURCE_DIR) / "examples/envs/static50.json");
}

TEST(PpoAttribution, InputGradientIsTheFiniteDifferenceOne) {
  PpoPolicyProbe probe(bundled_model());
  Rng rng(3);
  std::size_t checked = 0, agreeing = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> x(72);
    for (double& v : x) v = rng.chance(0.5) ? 1.0 : rng.uniform01();
    const int action = probe.greedy_action(x.data());
    std::vector<double> gradient(72);
    probe.margin_gradient(x.data(), action, gradient.data());
    for (std::size_t i = 0; i < 72; ++i) {
      const double h = 1e-6;
      std::vector<double> up = x, down = x;
      up[i] += h;
      down[i] -= h;
      double f_up = 0, f_down = 0;
      probe.margins(up.data(), 1, action, &f_up);
      probe.margins(down.data(), 1, action, &f_down);
      const double fd = (f_up - f_down) / (2 * h);
      ++checked;
      // A ReLU or the runner-up may switch within h of x: those few points differ.
      if (std::abs(fd - gradient[i]) <= 1e-6 * (1 + std::abs(gradient[i]))) ++agreeing;
    }
  }
  EXPECT_GE(agreeing, checked * 99 / 100) << agreeing << " of " << checked;
}

// Every attributed step of an episode meets the stated completeness tolerance.
TEST(PpoAttribution, IntegratedGradientsMeetTheirCompletenessTolerance) {
  const EpisodeTrace trace = trace_ppo_episode(bundled_model(), static50(), 3);
  ASSERT_GT(trace.steps.size(), 10u);
  PpoPolicyProbe probe(bundled_model());
  PpoAttributionOptions o;
  o.shapley = false;
  double worst = 0;
  const std::size_t stride = std::max<std::size_t>(1, trace.steps.size() / 40);
  for (std::size_t k = 0; k < trace.steps.size(); k += stride) {
    const PpoAttribution a = attribute_ppo(probe, trace.observation(k).data(), o, k);
    ASSERT_EQ(a.action, trace.steps[k].action_id) << "step " << k;
    EXPECT_TRUE(a.ig_exact) << "step " << k;  // a ReLU network: region by region
    EXPECT_TRUE(a.ig_within_tolerance) << "step " << k << ": error " << a.ig_completeness_error
                                       << " over " << a.ig_points << " points";
    EXPECT_LE(std::abs(a.ig_completeness_error), a.ig_tolerance) << "step " << k;
    EXPECT_EQ(a.ig_tolerance,
              o.ig_relative_tolerance * std::max(std::abs(a.value - a.value_baseline), 1e-3));
    double sum = 0;
    for (double v : a.integrated_gradients) sum += v;
    EXPECT_DOUBLE_EQ(sum - (a.value - a.value_baseline), a.ig_completeness_error);
    worst = std::max(worst, std::abs(a.ig_completeness_error) / a.ig_tolerance);
    // A beam at the baseline has x_i - 1 = 0: exactly 0.
    for (std::size_t b = 0; b < 72; ++b)
      if (trace.observation(k)[b] == 1.0) {
        EXPECT_EQ(a.integrated_gradients[b], 0.0);
      }
  }
  std::cout << "worst completeness error / tolerance: " << worst << "\n";
}

// The exact integral is the limit of the midpoint rule: 4096 points agree with it to about the
// midpoint rule's own completeness error.
TEST(PpoAttribution, ExactIntegralIsTheMidpointRulesLimit) {
  const EpisodeTrace trace = trace_ppo_episode(bundled_model(), static50(), 3);
  PpoPolicyProbe probe(bundled_model());
  PpoAttributionOptions exact, midpoint;
  exact.shapley = midpoint.shapley = false;
  midpoint.exact_regions = false;
  midpoint.ig_min_points = midpoint.ig_max_points = 4096;
  for (std::size_t k : {std::size_t{0}, trace.steps.size() / 3, trace.steps.size() - 1}) {
    const PpoAttribution a = attribute_ppo(probe, trace.observation(k).data(), exact, k);
    const PpoAttribution m = attribute_ppo(probe, trace.observation(k).data(), midpoint, k);
    ASSERT_TRUE(a.ig_exact);
    ASSERT_FALSE(m.ig_exact);
    EXPECT_EQ(m.ig_points, 4096);
    double scale = 0, difference = 0;
    for (std::size_t b = 0; b < 72; ++b) {
      scale += std::abs(a.integrated_gradients[b]);
      difference += std::abs(a.integrated_gradients[b] - m.integrated_gradients[b]);
    }
    EXPECT_LE(difference, 0.01 * scale + 10 * std::abs(m.ig_completeness_error)) << "step " << k;
    EXPECT_LE(std::abs(a.ig_completeness_error), 1e-9 * (1 + std::abs(a.value - a.value_baseline)))
        << "step " << k << ": " << a.ig_regions << " regions";
  }
}

TEST(PpoAttribution, SampledShapleyValuesAreEfficientWithExactNullPlayers) {
  const EpisodeTrace trace = trace_ppo_episode(bundled_model(), static50(), 1);
  PpoPolicyProbe probe(bundled_model());
  PpoAttributionOptions o;
  o.shapley_permutations = 40;
  for (std::size_t k : {std::size_t{0}, trace.steps.size() / 2, trace.steps.size() - 1}) {
    const PpoAttribution a = attribute_ppo(probe, trace.observation(k).data(), o, 7);
    ASSERT_TRUE(a.has_shapley);
    EXPECT_EQ(a.permutations, 40);
    double sum = 0;
    std::size_t players = 0;
    for (std::size_t b = 0; b < 72; ++b) {
      sum += a.shapley[b];
      if (trace.observation(k)[b] == 1.0) {
        EXPECT_EQ(a.shapley[b], 0.0);
      } else {
        ++players;
        EXPECT_GE(a.shapley_stderr[b], 0.0);
      }
    }
    EXPECT_EQ(players, a.players);
    EXPECT_NEAR(sum, a.value - a.value_baseline, 1e-9 * (1 + std::abs(a.value - a.value_baseline)));
    // Deterministic for a stream.
    const PpoAttribution again = attribute_ppo(probe, trace.observation(k).data(), o, 7);
    EXPECT_EQ(again.shapley, a.shapley);
  }
}

TEST(PpoTrace, IsEvalsEpisodeAndRoundTripsThroughVersion2) {
  const ppo::PpoModel& model = bundled_model();
  const forest::ForestConfig config = static50();
  const EpisodeTrace trace = trace_ppo_episode(model, config, 2);
  EXPECT_EQ(trace.policy, TracePolicy::kPpo);
  EXPECT_EQ(trace.agent_hash, ppo_model_hash(model));
  // The same actions as eval's greedy policy.
  const train::Policy policy = ppo::greedy_policy(model)();
  for (std::size_t k = 0; k < trace.steps.size(); ++k)
    ASSERT_EQ(policy(trace.observation(k).data()), trace.steps[k].action_id) << "step " << k;
  const EpisodeTrace back = trace_from_json(nlohmann::json::parse(trace_file_text(trace)), "t");
  EXPECT_FALSE(first_difference(trace, back).has_value())
      << first_difference(trace, back)->describe();
  EXPECT_EQ(trace_file_text(back), trace_file_text(trace));
}

}  // namespace
}  // namespace tpgx::explain
