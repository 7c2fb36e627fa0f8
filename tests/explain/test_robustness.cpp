// Certified robustness radii: sound (no sampled observation within the radius changes the path or
// the action), maximal for the bounds (no larger radius is provable by the same bounds), and
// never beyond an action change that re-running the agent finds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/tpg/agent_file.hpp"
#include "core/util/rng.hpp"
#include "explain/attribution.hpp"
#include "explain/robustness.hpp"
#include "explain/trace.hpp"
#include "tests/explain/explain_testing.hpp"

namespace tpgx::explain {
namespace {

using explain_test::bundled;
using explain_test::bundled_env;
using explain_test::random_agent;
using explain_test::study_forest;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct WinnerObserver : tpg::NullObserver {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> winners;
  void on_winner(std::uint32_t team, std::uint32_t edge) { winners.emplace_back(team, edge); }
};

// Samples observations in the certified box of every examined step (uniform points, the box's
// corners and faces, with the unread beams anywhere in [0, 1]) and requires the recorded path
// and action on each. Returns how many steps had a finite positive radius.
int check_sound(const tpg::Agent& agent, const EpisodeTrace& t, std::size_t max_steps, int samples,
                std::uint64_t seed) {
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  tpg::DecisionState state(compiled);
  DecisionCertifier certifier(agent, t);
  Rng rng(hash_seq({seed, 0x50D}));
  int positive = 0;
  const std::size_t stride = std::max<std::size_t>(1, t.steps.size() / max_steps);
  for (std::size_t k = 0; k < t.steps.size(); k += stride) {
    const CertifiedRadius c = certifier.certify(k);
    EXPECT_TRUE(c.recorded_proven) << "step " << k;
    positive += c.radius > 0 && std::isfinite(c.radius);
    WinnerObserver recorded;
    const auto obs = t.observation(k);
    tpg::decide(compiled, state, t.root_vertex, obs.data(), recorded);
    const std::vector<std::uint16_t> read = t.read_beams(k);
    std::vector<double> lo(t.observation_size), hi(t.observation_size);
    for (std::uint16_t b : read) certifier.beam_box(k, b, c.radius, lo[b], hi[b]);
    for (int s = 0; s < samples; ++s) {
      std::vector<double> x(t.observation_size);
      for (std::size_t b = 0; b < x.size(); ++b) x[b] = rng.uniform01();
      for (std::uint16_t b : read) {
        const int pick = s < 2 ? s : static_cast<int>(rng.below(s < samples / 2 ? 3 : 8));
        x[b] = pick == 0 ? lo[b] : pick == 1 ? hi[b] : rng.uniform(lo[b], hi[b]);
        // The box is widened by an ulp; the reading itself stays within the range.
        x[b] = std::clamp(x[b], 0.0, 1.0);
      }
      WinnerObserver seen;
      const tpg::Decision d = tpg::decide(compiled, state, t.root_vertex, x.data(), seen);
      EXPECT_EQ(d.action_id, t.steps[k].action_id) << "step " << k << ", sample " << s;
      EXPECT_EQ(seen.winners, recorded.winners) << "step " << k << ", sample " << s;
      if (d.action_id != t.steps[k].action_id) return positive;
    }
  }
  return positive;
}

// The radius is the edge of what the bounds prove: the next double up is not provable, nor any
// larger radius sampled; every smaller one sampled is (the predicate is monotone).
void check_maximal(const tpg::Agent& agent, const EpisodeTrace& t, std::size_t max_steps,
                   std::uint64_t seed) {
  DecisionCertifier certifier(agent, t);
  Rng rng(hash_seq({seed, 0x3A7}));
  const double range = t.config.reading_range();
  const std::size_t stride = std::max<std::size_t>(1, t.steps.size() / max_steps);
  for (std::size_t k = 0; k < t.steps.size(); k += stride) {
    const CertifiedRadius c = certifier.certify(k);
    if (std::isinf(c.radius)) {
      EXPECT_TRUE(certifier.provable(k, range)) << "step " << k;
      EXPECT_TRUE(certifier.provable(k, 1e300)) << "step " << k;
      continue;
    }
    ASSERT_TRUE(c.limited);
    EXPECT_TRUE(certifier.provable(k, c.radius)) << "step " << k;
    EXPECT_FALSE(certifier.provable(k, std::nextafter(c.radius, kInf))) << "step " << k;
    for (int s = 0; s < 20; ++s) {
      const double above = c.radius + (range - c.radius) * rng.uniform01() * rng.uniform01();
      if (above > c.radius) {
        EXPECT_FALSE(certifier.provable(k, above)) << "step " << k;
      }
      const double below = c.radius * rng.uniform01();
      EXPECT_TRUE(certifier.provable(k, below)) << "step " << k << " r " << below;
    }
  }
}

TEST(Robustness, RandomAgentsRadiiAreSound) {
  int positive = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const tpg::Agent agent = random_agent(seed);
    const EpisodeTrace t = trace_episode(agent, study_forest(), seed, 0);
    positive += check_sound(agent, t, 30, 200, seed);
  }
  EXPECT_GT(positive, 0) << "no decision with a finite positive radius: nothing was tested";
}

TEST(Robustness, RandomAgentsOfEveryInstructionRadiiAreSound) {
  int positive = 0;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    RandomAgentOptions o;
    o.teams = 3 + static_cast<int>(seed % 6);
    o.max_lines = 4 + static_cast<int>(seed % 9);
    o.every_instruction = true;  // min too
    const tpg::Agent agent = make_random_agent(2000 + seed, o);
    const EpisodeTrace t = trace_episode(agent, study_forest(), seed, 0);
    positive += check_sound(agent, t, 30, 200, seed);
  }
  EXPECT_GT(positive, 0) << "no decision with a finite positive radius: nothing was tested";
}

TEST(Robustness, BundledAgentsRadiiAreSound) {
  for (const auto& [agent_file, env_file, seed] :
       {std::tuple{"static50.json", "static50.json", 3}, {"dynamic.json", "dynamic.json", 1}}) {
    const tpg::Agent agent = bundled(agent_file);
    const EpisodeTrace t = trace_episode(agent, bundled_env(env_file), seed, 0);
    EXPECT_GT(check_sound(agent, t, 40, 300, seed), 0) << agent_file;
  }
}

TEST(Robustness, NoLargerRadiusIsProvable) {
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const tpg::Agent agent = random_agent(seed);
    check_maximal(agent, trace_episode(agent, study_forest(), seed, 0), 25, seed);
  }
  const tpg::Agent agent = bundled("static50.json");
  check_maximal(agent, trace_episode(agent, bundled_env("static50.json"), 3, 0), 40, 3);
}

// A counterfactual threshold is an observation that changes the action; the box of the
// certified radius cannot hold it.
TEST(Robustness, RadiusStaysBelowEveryActionChangeFound) {
  int compared = 0;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const tpg::Agent agent = random_agent(seed);
    const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
    const EpisodeTrace t = trace_episode(agent, study_forest(), seed, 0);
    DecisionCertifier certifier(agent, t);
    for (std::size_t k = 0; k < t.steps.size() && k < 20; ++k) {
      StepProbe probe(compiled, t, k);
      const CertifiedRadius c = certifier.certify(k);
      for (const BeamThreshold& th : counterfactual_thresholds(probe))
        for (const Crossing* x : {&th.lower, &th.upper}) {
          if (!x->found) continue;
          ++compared;
          EXPECT_LT(c.radius, std::abs(x->threshold - th.value) * t.config.reading_range())
              << "seed " << seed << " step " << k << " beam " << th.beam;
        }
    }
  }
  EXPECT_GT(compared, 0);
}

TEST(Robustness, EpisodeSummaryListsTheSmallestRadiiFirst) {
  const tpg::Agent agent = random_agent(3);
  const EpisodeTrace t = trace_episode(agent, study_forest(), 3, 0);
  const RobustnessSummary s = certify_episode(agent, t, 5);
  ASSERT_EQ(s.steps.size(), t.steps.size());
  EXPECT_EQ(s.radius.count, t.steps.size());
  ASSERT_EQ(s.least_robust.size(), std::min<std::size_t>(5, t.steps.size()));
  for (std::size_t i = 1; i < s.least_robust.size(); ++i)
    EXPECT_LE(s.steps[s.least_robust[i - 1]].radius, s.steps[s.least_robust[i]].radius);
  // Every step left out is at least as robust as the last one listed.
  const double cut = s.steps[s.least_robust.back()].radius;
  for (const CertifiedRadius& c : s.steps)
    if (std::find(s.least_robust.begin(), s.least_robust.end(), c.step) == s.least_robust.end()) {
      EXPECT_GE(c.radius, cut) << "step " << c.step;
    }
  const nlohmann::ordered_json j = robustness_to_json(t, s);
  EXPECT_EQ(j["format"], kRobustnessFormatName);
  EXPECT_EQ(j["radii"].size(), t.steps.size());
}

// With a single-value box the bounds are the engine's own arithmetic: the bids of the trace.
TEST(Robustness, ZeroRadiusBoundsAreTheRecordedBids) {
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const tpg::Agent agent = random_agent(seed);
    const EpisodeTrace t = trace_episode(agent, study_forest(), seed, 0);
    std::vector<BidInterval> registers;
    for (std::size_t k = 0; k < t.steps.size() && k < 30; ++k) {
      const auto obs = t.observation(k);
      for (const ProgramRun& run : t.programs(k)) {
        const BidInterval b =
            ProgramBounds(agent, agent.programs[run.program])(obs.data(), obs.data(), registers);
        if (std::isnan(run.raw_bid)) {
          EXPECT_TRUE(b.may_nan && !b.has_value());
        } else {
          EXPECT_FALSE(b.may_nan);
          EXPECT_EQ(b.lo, run.raw_bid);
          EXPECT_EQ(b.hi, run.raw_bid);
        }
      }
    }
  }
}

}  // namespace
}  // namespace tpgx::explain

namespace tpgx::explain {
namespace {

// The tight bounds of cos, sin and tan hold every value libm computes inside the interval,
// critical points and large arguments included; and they are tighter than [-1, 1] on small
// intervals (else robustness would certify nothing).
TEST(Robustness, TightPeriodicBoundsHoldEverySample) {
  Rng rng(2024);
  int tighter = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double scale = trial % 10 == 0 ? 1e6 : trial % 3 == 0 ? 100 : 4;
    const double lo = rng.uniform(-scale, scale);
    const double width = std::pow(10.0, rng.uniform(-12, 0.8));
    // Now and then an interval that starts at a critical point or a pole (as computed).
    const double start =
        trial % 7 == 0 ? std::round(lo / M_PI) * M_PI + (trial % 2) * M_PI / 2 : lo;
    const BidInterval a{start, start + width, false};
    for (tpg::Opcode op : {tpg::Opcode::cos, tpg::Opcode::sin, tpg::Opcode::tan}) {
      const BidInterval b = apply_interval(op, a, a, PeriodicBounds::kTight);
      ASSERT_FALSE(b.may_nan);
      tighter += op != tpg::Opcode::tan && b.hi - b.lo < 1.0;
      for (int s = 0; s < 12; ++s) {
        const double x = s == 0 ? a.lo : s == 1 ? a.hi : rng.uniform(a.lo, a.hi);
        const double y = tpg::apply_opcode(op, x, x);
        ASSERT_GE(y, b.lo) << tpg::opcode_name(op) << " of " << x << " in [" << a.lo << ", " << a.hi
                           << "]";
        ASSERT_LE(y, b.hi) << tpg::opcode_name(op) << " of " << x << " in [" << a.lo << ", " << a.hi
                           << "]";
      }
    }
  }
  EXPECT_GT(tighter, 10000);
}

}  // namespace
}  // namespace tpgx::explain
