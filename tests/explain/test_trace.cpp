// Traces: they record exactly the untraced engine's decisions, replay identically, round-trip
// through JSON bit for bit, and bad trace files fail with an error naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/tpg/agent_file.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/csv.hpp"
#include "core/util/json_config.hpp"
#include "explain/episode.hpp"
#include "explain/trace.hpp"
#include "explain/trace_compare.hpp"
#include "explain/trace_json.hpp"
#include "tests/explain/explain_testing.hpp"

namespace tpgx::explain {
namespace {

using explain_test::fixture_agent;
using explain_test::play_untraced;
using explain_test::random_agent;
using explain_test::study_forest;

void expect_same_decisions(const tpg::Agent& agent, std::uint64_t seed, std::uint32_t root) {
  const EpisodeTrace trace = trace_episode(agent, study_forest(), seed, root);
  const auto untraced = play_untraced(agent, study_forest(), seed, agent.roots[root]);
  ASSERT_EQ(trace.steps.size(), untraced.actions.size()) << "seed " << seed << " root " << root;
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    ASSERT_EQ(trace.steps[i].action_id, untraced.actions[i]) << "seed " << seed << " step " << i;
    // path_length counts the final action vertex too.
    ASSERT_EQ(trace.steps[i].visit_count + 1, untraced.path_lengths[i])
        << "seed " << seed << " step " << i;
  }
  EXPECT_EQ(trace.outcome, untraced.outcome);
}

TEST(Trace, GivesTheUntracedDecisionsOfRandomAgents) {
  for (std::uint64_t a = 0; a < 6; ++a)
    for (std::uint64_t seed = 0; seed < 8; ++seed) expect_same_decisions(random_agent(a), seed, 0);
}

TEST(Trace, GivesTheUntracedDecisionsOfGegelatiAgents) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const tpg::Agent best = fixture_agent("gegelati_best.dot");
  for (std::uint64_t seed = 0; seed < 10; ++seed) expect_same_decisions(best, seed, 0);
  const tpg::Agent full = fixture_agent("gegelati_full.dot");
  for (std::uint32_t root = 0; root < full.roots.size(); root += 5)
    expect_same_decisions(full, root, root);
}

// Everything a step records agrees with itself and with the agent.
TEST(Trace, StepRecordsAreConsistent) {
  const tpg::Agent agent = random_agent(4);
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  const EpisodeTrace t = trace_episode(agent, study_forest(), 3, 0);
  ASSERT_FALSE(t.steps.empty());
  EXPECT_EQ(t.agent_hash, tpg::agent_hash(agent));
  for (std::size_t i = 0; i < t.steps.size(); ++i) {
    const TraceStep& s = t.steps[i];
    EXPECT_EQ(s.step, i);
    EXPECT_EQ(s.outcome == forest::Outcome::Running, i + 1 < t.steps.size());
    std::set<std::uint32_t> expected_programs;
    for (const TeamVisit& v : t.path(i)) {
      const tpg::Team& team = agent.teams[v.team];
      ASSERT_EQ(v.bid_count, team.edges.size());
      double best = -INFINITY;
      for (std::size_t e = 0; e < v.bid_count; ++e) {
        const EdgeBid& b = t.edges(v)[e];
        EXPECT_EQ(b.program, team.edges[e].program);
        EXPECT_EQ(b.destination, team.edges[e].destination);
        EXPECT_TRUE(std::isnan(b.raw_bid) ? b.ranked_bid == -INFINITY : b.ranked_bid == b.raw_bid);
        best = std::max(best, b.ranked_bid);
        expected_programs.insert(b.program);
      }
      const EdgeBid& winner = t.edges(v)[v.winner];
      EXPECT_EQ(winner.ranked_bid, best);
      for (std::size_t e = v.winner + 1; e < v.bid_count; ++e)
        EXPECT_LT(t.edges(v)[e].ranked_bid, best);
      EXPECT_GE(v.margin, 0);
      if (v.bid_count == 1) {
        EXPECT_EQ(v.margin, INFINITY);
      }
    }
    const auto path = t.path(i);
    ASSERT_FALSE(path.empty());
    const EdgeBid& last = t.edges(path.back())[path.back().winner];
    EXPECT_EQ(last.destination, (tpg::VertexRef{tpg::VertexRef::kAction, s.action_vertex}));
    EXPECT_EQ(agent.actions[s.action_vertex].id, s.action_id);
    std::set<std::uint32_t> ran;
    for (const ProgramRun& r : t.programs(i)) {
      EXPECT_TRUE(ran.insert(r.program).second) << "a program runs once per decision";
      EXPECT_EQ(r.effective_lines, compiled.programs[r.program].line_count);
      for (const BeamRead& read : t.read_values(r))
        EXPECT_EQ(read.value, t.observation(i)[read.beam]);
    }
    EXPECT_EQ(ran, expected_programs);
    for (std::size_t b = 0; b < t.observation_size; ++b)
      EXPECT_EQ(t.observation(i)[b], t.distance(i)[b] / t.config.reading_range());
  }
}

// A margin is never NaN: ties, +inf against +inf and -inf against -inf give 0.
TEST(Trace, MarginOfInfiniteTiesIsZero) {
  constexpr double inf = INFINITY;
  EXPECT_EQ(margin_between(inf, inf), 0);
  EXPECT_EQ(margin_between(-inf, -inf), 0);
  EXPECT_EQ(margin_between(inf, 3), inf);
  EXPECT_EQ(margin_between(2, -inf), inf);
  TopTwoBids alone;
  alone.add(-inf);
  EXPECT_EQ(alone.margin(), inf);
  TopTwoBids tie;
  tie.add(1);
  tie.add(5);
  tie.add(5);
  EXPECT_EQ(tie.margin(), 0);
}

TEST(Trace, ReplayIsIdentical) {
  const tpg::Agent agent = random_agent(7);
  const EpisodeTrace a = trace_episode(agent, study_forest(), 11, 0);
  const EpisodeTrace b = trace_episode(agent, study_forest(), 11, 0);
  EXPECT_FALSE(first_difference(a, b).has_value());
  EXPECT_EQ(trace_file_text(a), trace_file_text(b));
}

TEST(Trace, ReusedTraceEqualsAFreshOne) {
  const tpg::Agent agent = random_agent(3);
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  const std::string hash = tpg::agent_hash(agent);
  EpisodeTrace reused;
  for (std::uint64_t seed : {4u, 9u, 4u}) {
    trace_episode_into(reused, agent, compiled, hash, study_forest(), seed, 0);
    const EpisodeTrace fresh = trace_episode(agent, study_forest(), seed, 0);
    const auto d = first_difference(fresh, reused);
    EXPECT_FALSE(d.has_value()) << d->describe();
    EXPECT_EQ(trace_file_text(fresh), trace_file_text(reused));
  }
}

TEST(Trace, FirstDifferenceNamesStepAndField) {
  const tpg::Agent agent = random_agent(2);
  const EpisodeTrace a = trace_episode(agent, study_forest(), 5, 0);
  ASSERT_GT(a.steps.size(), 2u);
  EpisodeTrace b = a;
  b.bids[b.path(2)[0].first_bid].raw_bid += 1;
  auto d = first_difference(a, b);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->step, 2);
  EXPECT_EQ(d->field, "path[0].edges[0].raw_bid");
  b = a;
  b.seed = 6;
  d = first_difference(a, b);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->step, -1);
  EXPECT_EQ(d->field, "seed");
  b = a;
  b.observations[a.observation_size + 3] = 0.5;
  d = first_difference(a, b);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->describe().substr(0, 30), "step 1, field observation[3]: ");
}

TEST(TraceJson, RoundTripsBitForBit) {
  for (std::uint64_t a = 0; a < 4; ++a) {
    const EpisodeTrace t = trace_episode(random_agent(a), study_forest(), a + 20, 0);
    const std::string text = trace_file_text(t);
    const EpisodeTrace back = trace_from_json(parse_json_text(text, "mem"), "mem");
    const auto d = first_difference(t, back);
    EXPECT_FALSE(d.has_value()) << d->describe();
    EXPECT_EQ(trace_file_text(back), text);
    EXPECT_EQ(trace_to_json(back), trace_to_json(t));
  }
}

TEST(TraceJson, EncodesNonFiniteBidsAsStrings) {
  // Random agents bid NaN and infinities; find a trace that has them.
  bool nan_seen = false, inf_seen = false;
  for (std::uint64_t a = 0; a < 12 && !(nan_seen && inf_seen); ++a) {
    const EpisodeTrace t = trace_episode(random_agent(a), study_forest(), 1, 0);
    for (const EdgeBid& b : t.bids) {
      nan_seen |= std::isnan(b.raw_bid);
      inf_seen |= std::isinf(b.raw_bid);
    }
    if (nan_seen || inf_seen) {
      const std::string text = trace_file_text(t);
      if (nan_seen) {
        EXPECT_NE(text.find("\"nan\""), std::string::npos);
      }
      EXPECT_EQ(text.find("null"), std::string::npos);
      const auto d = first_difference(t, trace_from_json(parse_json_text(text, "m"), "m"));
      EXPECT_FALSE(d.has_value()) << d->describe();
    }
  }
  EXPECT_TRUE(nan_seen && inf_seen) << "no random agent bid NaN and inf: widen the search";
}

TEST(TraceJson, StaysCompact) {
  const EpisodeTrace t = trace_episode(make_cautious_agent(), study_forest(), 0, 0);
  const std::size_t bytes = trace_file_text(t).size();
  EXPECT_LT(bytes / std::max<std::size_t>(t.steps.size(), 1), 3000u) << bytes << " bytes";
}

// Loading a damaged trace names the file and the field.
TEST(TraceJson, BadFilesFailWithTheField) {
  const EpisodeTrace t = trace_episode(random_agent(1), study_forest(), 2, 0);
  const nlohmann::json good = parse_json_text(trace_file_text(t), "good");
  auto expect_error = [&](nlohmann::json doc, const std::string& needle) {
    try {
      (void)trace_from_json(doc, "bad.json");
      ADD_FAILURE() << "accepted a trace with " << needle;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.json"), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  nlohmann::json d = good;
  d["format"] = "something-else";
  expect_error(d, "'format'");
  d = good;
  d["version"] = 3;
  expect_error(d, "'version'");
  d = good;
  d["policy"] = "dqn";
  expect_error(d, "'policy'");
  d = good;
  d.erase("seed");
  expect_error(d, "'seed': missing");
  d = good;
  d["steps"][0]["distances"].erase(0);
  expect_error(d, "'steps[0].distances'");
  d = good;
  d["steps"][0]["path"][0]["winner"] = 99;
  expect_error(d, "'steps[0].path[0].winner'");
  d = good;
  d["steps"][0]["path"][0]["edges"][0][1] = "big";
  expect_error(d, "'steps[0].path[0].edges[0][1]'");
  d = good;
  d["steps"][0]["path"][0]["edges"][0][2] = "X1";
  expect_error(d, "'steps[0].path[0].edges[0][2]'");
  d = good;
  d["steps"][0]["programs"][0][0] = 9999;  // a run on no edge of the path
  expect_error(d, "'steps[0].programs[0][0]'");
  d = good;
  d["steps"][0]["surprise"] = 1;
  expect_error(d, "'steps[0].surprise': unknown key");
  d = good;
  d["steps_taken"] = 99999;
  expect_error(d, "'steps_taken'");
  d = good;
  d["env"]["sim_step"] = "fast";
  expect_error(d, "sim_step");
  expect_error(nlohmann::json::array(), "a trace is a JSON object");
}

// Version 1 files (every field spelled out) still read, into the same trace that version 2
// writes and reads back.
TEST(TraceJson, ReadsVersion1) {
  const nlohmann::json v1 = load_json_file(std::filesystem::path(TPGX_SOURCE_DIR) /
                                           "fuzz/corpus/trace_json/four_steps.json");
  ASSERT_EQ(v1["version"], 1);
  const EpisodeTrace t = trace_from_json(v1, "v1.json");
  EXPECT_EQ(t.steps.size(), v1["steps"].size());
  for (std::size_t k = 0; k < t.steps.size(); ++k)
    for (std::size_t b = 0; b < t.observation_size; ++b)
      EXPECT_EQ(t.observation(k)[b], v1["steps"][k]["observation"][b].get<double>());
  const std::string v2 = trace_file_text(t);
  EXPECT_NE(v2.find("\"version\":2"), std::string::npos);
  const EpisodeTrace back = trace_from_json(parse_json_text(v2, "v2"), "v2.json");
  EXPECT_FALSE(first_difference(t, back).has_value()) << first_difference(t, back)->describe();
}

// Version 2 leaves out what it derives: no observation, no ranked bids, no margins.
TEST(TraceJson, Version2DerivesWhatItLeavesOut) {
  const EpisodeTrace t = trace_episode(random_agent(6), study_forest(), 1, 0);
  const nlohmann::json doc = parse_json_text(trace_file_text(t), "t");
  EXPECT_EQ(doc["version"], 2);
  EXPECT_EQ(doc["policy"], "tpg");
  EXPECT_FALSE(doc["steps"][0].contains("observation"));
  EXPECT_FALSE(doc["steps"][0]["path"][0].contains("margin"));
  EXPECT_EQ(doc["steps"][0]["path"][0]["edges"][0].size(), 3u);
  const EpisodeTrace back = trace_from_json(doc, "t");
  EXPECT_FALSE(first_difference(t, back).has_value()) << first_difference(t, back)->describe();
}

TEST(TraceJson, MissingOrMalformedFileIsAConfigError) {
  explain_test::TempDir dir;
  EXPECT_THROW(load_trace(dir / "absent.json"), ConfigError);
  write_file_atomic(dir / "broken.json", "{\"format\": ");
  EXPECT_THROW(load_trace(dir / "broken.json"), ConfigError);
  const EpisodeTrace t = trace_episode(random_agent(3), study_forest(), 0, 0);
  save_trace(t, dir / "t.json");
  EXPECT_FALSE(first_difference(t, load_trace(dir / "t.json")).has_value());
}

TEST(Trace, RejectsAnAgentThatDoesNotFit) {
  tpg::Agent agent = random_agent(0);
  EXPECT_THROW(trace_episode(agent, study_forest(), 0, 99), ConfigError);
  forest::ForestConfig narrow = study_forest();
  narrow.n_lidar_beams = 36;
  EXPECT_THROW(trace_episode(agent, narrow, 0, 0), ConfigError);
  agent.actions[0].id = 40;
  EXPECT_THROW(trace_episode(agent, study_forest(), 0, 0), ConfigError);
}

TEST(Trace, ObservationsOfTheWrongWidthNameTheirFile) {
  const ObservationTable table = parse_observation_csv("1,2,3\n4,5,6\n", "obs.csv", 0);
  try {
    trace_observations(random_agent(1), table, 0);
    ADD_FAILURE() << "accepted 3 values per row for a 72-beam agent";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "obs.csv: the observations have 3 values per row but the agent reads 72");
  }
}

}  // namespace
}  // namespace tpgx::explain
