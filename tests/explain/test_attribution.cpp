// Attribution: unread beams provably cannot change a decision, Shapley values are efficient and
// exact, every reported threshold flips the action there and not just before it.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "core/util/json_config.hpp"
#include "core/util/rng.hpp"
#include "explain/attribution.hpp"
#include "explain/trace.hpp"
#include "tests/explain/explain_testing.hpp"

namespace tpgx::explain {
namespace {

using explain_test::fixture_agent;
using explain_test::random_agent;
using explain_test::same_bits;
using explain_test::study_forest;

struct PathObserver : tpg::NullObserver {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> winners;
  std::vector<double> bids;
  void on_edge(std::uint32_t, std::uint32_t, double raw) { bids.push_back(raw); }
  void on_winner(std::uint32_t team, std::uint32_t edge) { winners.emplace_back(team, edge); }
};

// Property: beams outside the union of the executed programs' read sets never change the path,
// any bid on it, or the action, whatever values (even NaN and infinities) they take.
void check_unread_beams_do_not_matter(const tpg::Agent& agent, std::uint64_t seed,
                                      std::size_t max_steps) {
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  const EpisodeTrace t = trace_episode(agent, study_forest(), seed, 0);
  tpg::DecisionState state(compiled);
  Rng rng(hash_seq({seed, 77}));
  const double specials[] = {0.0, 1.0, -1.0, 1e300, NAN, INFINITY, -INFINITY, 0.5};
  for (std::size_t i = 0; i < t.steps.size() && i < max_steps; ++i) {
    const std::vector<std::uint16_t> read = t.read_beams(i);
    std::vector<char> is_read(t.observation_size, 0);
    for (auto b : read) is_read[b] = 1;
    PathObserver original;
    const auto obs = t.observation(i);
    const tpg::Decision d0 = tpg::decide(compiled, state, t.root_vertex, obs.data(), original);
    for (int trial = 0; trial < 6; ++trial) {
      std::vector<double> x(obs.begin(), obs.end());
      for (std::size_t b = 0; b < x.size(); ++b)
        if (!is_read[b])
          x[b] = trial < 3 ? rng.uniform01() : specials[rng.below(std::size(specials))];
      PathObserver changed;
      const tpg::Decision d1 = tpg::decide(compiled, state, t.root_vertex, x.data(), changed);
      ASSERT_EQ(d1.action_id, d0.action_id) << "step " << i;
      ASSERT_EQ(changed.winners, original.winners) << "step " << i;
      ASSERT_EQ(changed.bids.size(), original.bids.size());
      for (std::size_t k = 0; k < changed.bids.size(); ++k)
        ASSERT_TRUE(same_bits(changed.bids[k], original.bids[k])) << "step " << i << " bid " << k;
    }
  }
}

TEST(Attribution, UnreadBeamsNeverChangeTheDecision) {
  for (std::uint64_t a = 0; a < 6; ++a) check_unread_beams_do_not_matter(random_agent(a), a, 150);
  check_unread_beams_do_not_matter(make_cautious_agent(), 0, 300);
}

TEST(Attribution, UnreadBeamsNeverChangeGegelatiDecisions) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  check_unread_beams_do_not_matter(fixture_agent("gegelati_best.dot"), 4, 300);
}

// Shapley values by definition: the mean marginal contribution over all n! orders.
std::vector<double> shapley_by_permutations(StepProbe& probe) {
  const auto& beams = probe.read_beams();
  const auto& original = probe.observation();
  std::vector<std::size_t> order(beams.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> phi(beams.size(), 0);
  double count = 0;
  do {
    std::vector<double> x = original;
    for (auto b : beams) x[b] = kBeamBaseline;
    double previous = probe.path_margin(x.data());
    for (std::size_t i : order) {
      x[beams[i]] = original[beams[i]];
      const double v = probe.path_margin(x.data());
      phi[i] += v - previous;
      previous = v;
    }
    ++count;
  } while (std::next_permutation(order.begin(), order.end()));
  for (double& p : phi) p /= count;
  return phi;
}

// Steps of random agents' traces with min_beams..max_beams read beams (or, with `players`, read
// beams not recorded at the baseline).
template <class F>
void for_each_step(std::size_t min_beams, std::size_t max_beams, std::size_t wanted, F&& f,
                   bool players = false) {
  std::size_t done = 0;
  for (std::uint64_t a = 0; a < 40 && done < wanted; ++a) {
    const tpg::Agent agent = random_agent(a);
    const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
    const EpisodeTrace t = trace_episode(agent, study_forest(), a, 0);
    for (std::size_t i = 0; i < t.steps.size() && done < wanted; i += 7) {
      std::size_t n = 0;
      for (auto b : t.read_beams(i)) n += !players || t.observation(i)[b] != kBeamBaseline;
      if (n < min_beams || n > max_beams) continue;
      StepProbe probe(compiled, t, i);
      f(probe, t, i);
      ++done;
    }
  }
  EXPECT_EQ(done, wanted) << "not enough steps with " << min_beams << ".." << max_beams
                          << " read beams";
}

double tolerance(const Attribution& a) {
  double scale = std::max({1.0, std::abs(a.value_all), std::abs(a.value_baseline)});
  for (const auto& b : a.beams) scale = std::max(scale, std::abs(b.shapley));
  return 1e-9 * scale * static_cast<double>(a.beams.size() + 1);
}

TEST(Attribution, ExactShapleyIsEfficientAndMatchesTheDefinition) {
  for_each_step(1, 6, 25, [](StepProbe& probe, const EpisodeTrace&, std::size_t) {
    const Attribution a = attribute(probe, {}, 1);
    ASSERT_TRUE(a.exact);
    double sum = 0;
    for (const auto& b : a.beams) sum += b.shapley;
    EXPECT_NEAR(sum, a.value_all - a.value_baseline, tolerance(a));
    const std::vector<double> reference = shapley_by_permutations(probe);
    for (std::size_t i = 0; i < reference.size(); ++i)
      EXPECT_NEAR(a.beams[i].shapley, reference[i], tolerance(a)) << "beam " << a.beams[i].beam;
    // A beam already at the baseline contributes nothing.
    for (const auto& b : a.beams)
      if (b.value == kBeamBaseline) {
        EXPECT_EQ(b.shapley, 0);
      }
  });
}

// The memoised coalition values are path_margin's, bit for bit, for random coalitions (random
// agents and the GEGELATI fixture agents), so attribute() computes what it always did.
TEST(Attribution, CoalitionMarginIsPathMarginBitForBit) {
  Rng rng(11);
  const auto check = [&](StepProbe& probe, const EpisodeTrace& t, std::size_t i) {
    std::vector<std::uint16_t> players;
    for (auto b : probe.read_beams())
      if (t.observation(i)[b] != kBeamBaseline) players.push_back(b);
    CoalitionMargin v(probe, players);
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<char> on(players.size());
      std::vector<double> x = probe.observation();
      for (std::size_t k = 0; k < players.size(); ++k) {
        on[k] = static_cast<char>(rng.chance(0.5));
        if (!on[k]) x[players[k]] = kBeamBaseline;
      }
      const double fast = v(on), reference = probe.path_margin(x.data());
      ASSERT_TRUE(std::bit_cast<std::uint64_t>(fast) == std::bit_cast<std::uint64_t>(reference))
          << "step " << i << " trial " << trial << ": " << fast << " vs " << reference;
    }
  };
  for_each_step(1, 40, 60, check, true);
  if (!std::filesystem::exists(tpgx::testing::gegelati_fixture_dir() / "gegelati_full.dot")) return;
  for (const char* name : {"gegelati_best.dot", "gegelati_full.dot"}) {
    const tpg::Agent agent = fixture_agent(name);
    const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
    const EpisodeTrace t = trace_episode(agent, study_forest(), 2, 0);
    for (std::size_t i = 0; i < t.steps.size(); i += 11) {
      StepProbe probe(compiled, t, i);
      check(probe, t, i);
    }
  }
}

// The sweep that searches thresholds decides as the engine does, for any value of the beam.
TEST(Attribution, BeamSweepDecidesAsTheEngine) {
  Rng rng(13);
  const double specials[] = {0.0, -0.0, 1.0, NAN, INFINITY, -INFINITY, 1e300, -2.0};
  for_each_step(1, 72, 80, [&](StepProbe& probe, const EpisodeTrace&, std::size_t i) {
    BeamSweep sweep(probe);
    std::vector<double> x = probe.observation();
    for (std::uint16_t beam : probe.read_beams()) {
      sweep.select(beam);
      for (int trial = 0; trial < 12; ++trial) {
        const double v = trial < 8 ? rng.uniform01() : specials[rng.below(std::size(specials))];
        x[beam] = v;
        const tpg::Decision engine = probe.decide(x.data());
        const tpg::Decision fast = sweep.decide(v);
        ASSERT_EQ(fast.action_id, engine.action_id)
            << "step " << i << " beam " << beam << " = " << v;
        ASSERT_EQ(fast.action_vertex, engine.action_vertex);
        ASSERT_EQ(fast.path_length, engine.path_length);
      }
      x[beam] = probe.observation()[beam];
    }
  });
}

TEST(Attribution, SampledShapleyIsEfficientAndDeterministic) {
  for_each_step(
      2, 72, 10,
      [](StepProbe& probe, const EpisodeTrace&, std::size_t) {
        AttributionOptions o;
        o.exact_cap = 0;  // force sampling
        o.permutations = 300;
        const Attribution a = attribute(probe, o, 5);
        ASSERT_FALSE(a.exact);
        double sum = 0;
        for (const auto& b : a.beams) sum += b.shapley;
        EXPECT_NEAR(sum, a.value_all - a.value_baseline, tolerance(a));
        const Attribution again = attribute(probe, o, 5);
        for (std::size_t i = 0; i < a.beams.size(); ++i)
          EXPECT_EQ(a.beams[i].shapley, again.beams[i].shapley);
      },
      /*players=*/true);
}

TEST(Attribution, PathMarginOfTheRecordedObservationIsTheSmallestRecordedMargin) {
  for_each_step(0, 72, 30, [](StepProbe& probe, const EpisodeTrace& t, std::size_t i) {
    double smallest = kMarginClamp;
    for (const TeamVisit& v : t.path(i))
      smallest = std::min(smallest, std::min(v.margin, kMarginClamp));
    EXPECT_EQ(probe.path_margin(probe.observation().data()), smallest);
  });
}

// Every reported threshold flips the action at the threshold and keeps it one double before.
void check_thresholds(const tpg::Agent& agent, std::uint64_t seed, std::size_t stride,
                      std::size_t& found) {
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  const EpisodeTrace t = trace_episode(agent, study_forest(), seed, 0);
  for (std::size_t i = 0; i < t.steps.size(); i += stride) {
    StepProbe probe(compiled, t, i);
    for (const BeamThreshold& th : counterfactual_thresholds(probe)) {
      for (const Crossing* c : {&th.lower, &th.upper}) {
        if (!c->found) continue;
        ++found;
        std::vector<double> x = probe.observation();
        EXPECT_EQ(c->before, std::nextafter(c->threshold, th.value));
        x[th.beam] = c->threshold;
        const tpg::Decision at = probe.decide(x.data());
        EXPECT_NE(at.action_id, probe.action_id()) << "step " << i << " beam " << th.beam;
        EXPECT_EQ(at.action_id, c->new_action_id);
        x[th.beam] = c->before;
        EXPECT_EQ(probe.decide(x.data()).action_id, probe.action_id())
            << "step " << i << " beam " << th.beam;
        EXPECT_GE(c->threshold, 0.0);
        EXPECT_LE(c->threshold, 1.0);
        if (c == &th.lower) {
          EXPECT_LT(c->threshold, th.value);
        } else {
          EXPECT_GT(c->threshold, th.value);
        }
      }
    }
  }
}

TEST(Attribution, ThresholdsFlipTheActionThereAndNotJustBefore) {
  std::size_t found = 0;
  for (std::uint64_t a = 0; a < 6; ++a) check_thresholds(random_agent(a), a, 3, found);
  check_thresholds(make_cautious_agent(), 1, 5, found);
  EXPECT_GT(found, 20u);
}

TEST(Attribution, GegelatiThresholdsFlipTheAction) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  std::size_t found = 0;
  check_thresholds(fixture_agent("gegelati_best.dot"), 3, 3, found);
  EXPECT_GT(found, 0u);
}

TEST(Attribution, ProbeRejectsAnotherAgent) {
  const EpisodeTrace t = trace_episode(random_agent(1), study_forest(), 0, 0);
  const tpg::CompiledAgent other = tpg::compile_agent(random_agent(2));
  std::size_t rejected = 0;
  for (std::size_t i = 0; i < t.steps.size(); ++i) {
    try {
      StepProbe probe(other, t, i);
    } catch (const ConfigError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 0u);
}

TEST(Attribution, FragileStepsComeSmallestMarginFirst) {
  const EpisodeTrace t = trace_episode(random_agent(5), study_forest(), 2, 0);
  const auto fragile = fragile_steps(t, 10);
  ASSERT_FALSE(fragile.empty());
  for (std::size_t k = 1; k < fragile.size(); ++k)
    EXPECT_LE(fragile[k - 1].margin, fragile[k].margin);
  for (std::size_t i = 0; i < t.steps.size(); ++i)
    for (const TeamVisit& v : t.path(i)) EXPECT_GE(v.margin, fragile.front().margin);
}

TEST(Attribution, FidelityRatesAreFractions) {
  const tpg::Agent agent = random_agent(8);
  const EpisodeTrace t = trace_episode(agent, study_forest(), 0, 0);
  const auto rows = fidelity_check(tpg::compile_agent(agent), t, 3, {}, 40);
  ASSERT_EQ(rows.size(), 3u);
  for (const FidelityRow& r : rows) {
    EXPECT_GE(r.top_change_rate, 0);
    EXPECT_LE(r.top_change_rate, 1);
    EXPECT_GE(r.random_change_rate, 0);
    EXPECT_LE(r.random_change_rate, 1);
  }
}

TEST(Attribution, ExplainStepWithoutAgentReportsTheTraceOnly) {
  const EpisodeTrace t = trace_episode(random_agent(3), study_forest(), 0, 0);
  const StepExplanation e = explain_step(nullptr, t, 0);
  EXPECT_FALSE(e.has_agent);
  EXPECT_EQ(e.read_beams, t.read_beams(0));
  EXPECT_THROW(explain_step(nullptr, t, t.steps.size()), ConfigError);
  const auto j = why_to_json(nullptr, t, e, fragile_steps(t, 3), {});
  EXPECT_TRUE(j["attribution"].is_null());
  EXPECT_EQ(j["read_beams"].size() + j["unread_beams"]["beams"].size(), t.observation_size);
}

}  // namespace
}  // namespace tpgx::explain
