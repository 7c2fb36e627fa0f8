// The trace, stats and why commands, run through the built tpg-explain.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/tpg/agent_file.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"
#include "explain/answer.hpp"
#include "explain/trace_json.hpp"
#include "tests/explain/explain_testing.hpp"

namespace tpgx::explain {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

// A path as one shell word (streamed: GCC 12 warns falsely on "'" + string).
std::string quoted(const fs::path& p) {
  std::ostringstream s;
  s << '\'' << p.string() << '\'';
  return s.str();
}

CliRun run_cli(const explain_test::TempDir& dir, const std::string& args) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string command =
      quoted(TPGX_CLI_PATH) + " " + args + " >" + quoted(out) + " 2>" + quoted(err);
  const int raw = std::system(command.c_str());
  CliRun r;
  r.code = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

fs::path env_file() { return fs::path(TPGX_SOURCE_DIR) / "examples" / "envs" / "static50.json"; }

class ExplainCli : public ::testing::Test {
 protected:
  void SetUp() override {
    tpg::save_agent(explain_test::random_agent(4), agent_);
    tpg::save_agent(explain_test::random_agent(5), other_);
  }
  explain_test::TempDir dir_;
  fs::path agent_ = dir_ / "agent.json", other_ = dir_ / "other.json", trace_ = dir_ / "trace.json";
  std::string trace_cmd() const {
    return "trace " + quoted(agent_) + " --env " + quoted(env_file()) + " --seed 3 -o " +
           quoted(trace_);
  }
};

TEST_F(ExplainCli, TraceWritesAVerifiableTrace) {
  CliRun r = run_cli(dir_, trace_cmd());
  ASSERT_EQ(r.code, 0) << r.err;
  const EpisodeTrace t = load_trace(trace_);
  EXPECT_EQ(t.seed, 3u);
  EXPECT_EQ(t.agent_hash, tpg::agent_hash(tpg::load_agent(agent_)));
  r = run_cli(dir_, "trace --verify " + quoted(trace_) + " " + quoted(agent_));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("identical"), std::string::npos);
}

TEST_F(ExplainCli, VerifyNamesTheFirstDifference) {
  ASSERT_EQ(run_cli(dir_, trace_cmd()).code, 0);
  nlohmann::json doc = load_json_file(trace_);
  ASSERT_GT(doc["steps"].size(), 1u);
  doc["steps"][1]["path"][0]["winner"] =
      doc["steps"][1]["path"][0]["winner"].get<int>() == 0 ? 1 : 0;
  const fs::path tampered = dir_ / "tampered.json";
  write_file_atomic(tampered, doc.dump());
  CliRun r = run_cli(dir_, "trace --verify " + quoted(tampered) + " " + quoted(agent_));
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("step 1, field path[0].winner"), std::string::npos) << r.out;

  doc = load_json_file(trace_);
  // Version 2 carries the distances; the observation is derived from them on reading.
  doc["steps"][0]["distances"][5] = 0.123;
  write_file_atomic(tampered, doc.dump());
  r = run_cli(dir_, "trace --verify " + quoted(tampered) + " " + quoted(agent_));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("step 0, field observation[5]"), std::string::npos) << r.out;

  r = run_cli(dir_, "trace --verify " + quoted(trace_) + " " + quoted(other_));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("agent_hash"), std::string::npos) << r.out;
}

TEST_F(ExplainCli, BadInputsExitWith2) {
  write_file_atomic(dir_ / "junk.json", "{\"format\":\"tpg-explain-trace\",\"version\":1}");
  CliRun r = run_cli(dir_, "trace --verify " + quoted(dir_ / "junk.json") + " " + quoted(agent_));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("junk.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("agent_hash"), std::string::npos) << r.err;
  r = run_cli(dir_, "trace " + quoted(agent_) + " --env " + quoted(env_file()) +
                        " --seed 1 --root 999 -o " + quoted(trace_));
  EXPECT_EQ(r.code, 2) << r.err;
  r = run_cli(dir_, "stats " + quoted(agent_) + " --env " + quoted(env_file()) + " --seeds 5..2");
  EXPECT_EQ(r.code, 2) << r.err;
  r = run_cli(dir_, "why " + quoted(dir_ / "absent.json") + " --step 0");
  EXPECT_EQ(r.code, 2) << r.err;
}

TEST_F(ExplainCli, StatsJson) {
  const fs::path out = dir_ / "stats.json";
  CliRun r = run_cli(dir_, "stats " + quoted(agent_) + " --env " + quoted(env_file()) +
                               " --seeds 0..4 --json -o " + quoted(out));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json printed = parse_json_text(r.out, "stdout");
  EXPECT_EQ(printed, load_json_file(out));
  EXPECT_EQ(printed["format"], "tpg-explain-stats");
  EXPECT_EQ(printed["episodes"], 5);
  EXPECT_TRUE(printed["teams"].is_array());
  EXPECT_TRUE(printed["structure"]["dominator_teams"].is_array());
  r = run_cli(dir_, "stats " + quoted(agent_) + " --env " + quoted(env_file()) + " --seeds 0..1");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("never winning edges"), std::string::npos) << r.out;
}

TEST_F(ExplainCli, WhyJson) {
  ASSERT_EQ(run_cli(dir_, trace_cmd()).code, 0);
  CliRun r = run_cli(dir_, "why " + quoted(trace_) + " --step 1 --json " + quoted(agent_));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json why = parse_json_text(r.out, "stdout");
  EXPECT_EQ(why["format"], "tpg-explain-why");
  EXPECT_EQ(why["step"], 1);
  EXPECT_TRUE(why["attribution"]["quantity"].is_string());
  EXPECT_EQ(why["read_beams"].size() + why["unread_beams"]["beams"].size(), 72u);
  EXPECT_EQ(why["unread_beams"]["attribution"], 0);
  EXPECT_TRUE(why["thresholds"].is_array());
  EXPECT_TRUE(why["fragile_steps"].is_array());
  // The same through --agent; without the agent, no attribution; with another agent, an error.
  r = run_cli(dir_, "why " + quoted(trace_) + " --step 1 --json --agent " + quoted(agent_));
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(parse_json_text(r.out, "stdout"), why);
  r = run_cli(dir_, "why " + quoted(trace_) + " --step 1 --json");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(parse_json_text(r.out, "stdout")["attribution"].is_null());
  r = run_cli(dir_, "why " + quoted(trace_) + " --step 1 " + quoted(other_));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("hash"), std::string::npos) << r.err;
  r = run_cli(dir_, "why " + quoted(trace_) + " --step 100000 " + quoted(agent_));
  EXPECT_EQ(r.code, 2);
  r = run_cli(dir_, "why " + quoted(trace_) + " " + quoted(agent_));
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("most fragile steps"), std::string::npos) << r.out;
}

// Every number of the answer paragraph is a number of the why document's tables.
// The bundled static50 agent, whose decisions read beams that see obstacles (a random agent's
// first steps often read only beams at the baseline: no Shapley value, no flip to check).
TEST_F(ExplainCli, AnswerParagraphIsMadeOfTheTablesNumbers) {
  const fs::path agent = fs::path(TPGX_SOURCE_DIR) / "examples/agents/static50.json";
  ASSERT_EQ(run_cli(dir_, "trace " + quoted(agent) + " --env " + quoted(env_file()) +
                              " --seed 0 -o " + quoted(trace_))
                .code,
            0);
  const EpisodeTrace trace = load_trace(trace_);
  std::size_t checked_flips = 0, checked_beams = 0;
  // 8 steps spread over the episode; the text output (the same computation printed again) is
  // compared on the first 3 only: each `why` computes Shapley values and flips, seconds each.
  constexpr std::size_t kSteps = 8, kTextSteps = 3;
  for (std::size_t i = 0; i < kSteps; ++i) {
    const std::size_t step = i * (trace.steps.size() - 1) / (kSteps - 1);
    const std::string args =
        "why " + quoted(trace_) + " " + quoted(agent) + " --step " + std::to_string(step);
    CliRun json_run = run_cli(dir_, args + " --json");
    ASSERT_EQ(json_run.code, 0) << json_run.err;
    const nlohmann::json why = parse_json_text(json_run.out, "stdout");
    const nlohmann::json& answer = why["answer"];
    const std::string text = answer["text"];
    // The text output starts with the same paragraph.
    if (i < kTextSteps) {
      CliRun text_run = run_cli(dir_, args);
      ASSERT_EQ(text_run.code, 0);
      EXPECT_EQ(text_run.out.rfind(text + "\n\n", 0), 0u) << text_run.out.substr(0, 400);
    }
    EXPECT_EQ(text.rfind("Step " + std::to_string(step) + ": action " +
                             std::to_string(why["action"]["id"].get<int>()),
                         0),
              0u)
        << text;
    if (why["path"].empty()) continue;
    const nlohmann::json& last = why["path"].back();
    EXPECT_EQ(answer["team"], last["team"]);
    EXPECT_EQ(answer["edge"], last["winner"]);
    EXPECT_EQ(answer["margin"], last["margin"]);
    EXPECT_EQ(answer["bid"], last["edges"][last["winner"].get<std::size_t>()]["ranked_bid"]);
    EXPECT_NE(text.find("T" + std::to_string(last["team"].get<int>()) + " picked it"),
              std::string::npos)
        << text;
    if (!answer["runner_up"].is_null()) {
      const double margin = JsonReader(answer["margin"], "answer").number();
      EXPECT_NE(text.find("a margin of " + answer_number(margin)), std::string::npos) << text;
    }
    // The top beams: the largest |Shapley| of the read beams, with their values.
    std::vector<std::pair<double, int>> ranked;
    for (const auto& b : why["read_beams"]) {
      const double phi = JsonReader(b["shapley"], "shapley").number();
      if (phi != 0) ranked.emplace_back(-std::abs(phi), b["beam"].get<int>());
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    ASSERT_EQ(answer["top_beams"].size(), std::min<std::size_t>(ranked.size(), 3));
    for (std::size_t i = 0; i < answer["top_beams"].size(); ++i) {
      const nlohmann::json& top = answer["top_beams"][i];
      EXPECT_EQ(top["beam"], ranked[i].second);
      for (const auto& b : why["read_beams"])
        if (b["beam"] == top["beam"]) {
          EXPECT_EQ(top["shapley"], b["shapley"]);
          EXPECT_EQ(top["value"], b["value"]);
          EXPECT_NE(text.find(b["name"].get<std::string>()), std::string::npos) << text;
        }
      char shapley[32];
      std::snprintf(shapley, sizeof shapley, "%+.3g", JsonReader(top["shapley"], "s").number());
      EXPECT_NE(text.find(shapley), std::string::npos) << shapley << " in " << text;
      ++checked_beams;
    }
    // The nearest flip: the confirmed crossing closest to its beam's value.
    double best = INFINITY;
    nlohmann::json nearest;
    for (const auto& t : why["thresholds"])
      for (const auto& c : t["crossings"]) {
        const double d = std::abs(JsonReader(c["threshold"], "t").number() -
                                  JsonReader(t["value"], "v").number());
        if (d < best) {
          best = d;
          nearest = {{"beam", t["beam"]}, {"threshold", c["threshold"]}, {"new", c["new_action"]}};
        }
      }
    if (nearest.is_null()) {
      EXPECT_TRUE(answer["nearest_flip"].is_null());
    } else {
      ASSERT_FALSE(answer["nearest_flip"].is_null()) << text;
      EXPECT_EQ(answer["nearest_flip"]["beam"], nearest["beam"]);
      EXPECT_EQ(answer["nearest_flip"]["threshold"], nearest["threshold"]);
      EXPECT_EQ(answer["nearest_flip"]["new_action"], nearest["new"]);
      EXPECT_NE(text.find("gives action " + std::to_string(nearest["new"].get<int>())),
                std::string::npos)
          << text;
      const double metres = JsonReader(answer["nearest_flip"]["threshold_distance"], "d").number();
      EXPECT_NE(text.find(answer_metres(metres)), std::string::npos) << text;
      ++checked_flips;
    }
    // With the agent, the paragraph ends with the step's certified radius (issue 20): the same
    // number as the document's certified_radius object.
    ASSERT_TRUE(why.contains("certified_radius")) << args;
    EXPECT_EQ(answer["certified_radius"], why["certified_radius"]["radius"]);
    const double radius = JsonReader(answer["certified_radius"], "r").number();
    EXPECT_NE(text.find(std::isinf(radius) ? std::string("no reading of the read beams")
                                           : "less than " + answer_metres(radius) + " each"),
              std::string::npos)
        << text;
    // Every edge carries its program as a formula.
    for (const auto& e : last["edges"])
      EXPECT_NE(e["formula"]["exact"].get<std::string>().find("bid = "), std::string::npos);
  }
  EXPECT_GT(checked_beams, 0u);
  EXPECT_GT(checked_flips, 0u);
}

// A GEGELATI agent of another environment, explained on its own recorded observations: the
// decisions are GEGELATI's, and the forest-only parts are said to be left out.
TEST_F(ExplainCli, WhyOnRecordedObservationsOfTheGegelatiFixtures) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const fs::path fixtures = tpgx::testing::gegelati_fixture_dir();
  const fs::path observations = fixtures / "observations.csv";
  const auto expected_best = tpgx::testing::read_csv_rows(fixtures / "expected_best.csv");
  const auto expected_full = tpgx::testing::read_csv_rows(fixtures / "expected_full.csv");
  for (int row : {0, 7, 123, 499}) {
    CliRun r =
        run_cli(dir_, "why " + quoted(fixtures / "gegelati_best.dot") + " --observations " +
                          quoted(observations) + " --row " + std::to_string(row) + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json why = parse_json_text(r.out, "stdout");
    EXPECT_EQ(why["source"], "observations");
    EXPECT_EQ(why["step"], row);
    EXPECT_EQ(std::to_string(why["action"]["id"].get<int>()),
              expected_best[static_cast<std::size_t>(row)][2]);
    EXPECT_TRUE(why["attribution"].is_object());
    EXPECT_EQ(why["answer"]["text"].get<std::string>().rfind("Step " + std::to_string(row), 0), 0u);
    for (const auto& b : why["read_beams"]) EXPECT_TRUE(b["distance"].is_null());
  }
  // Another root of the full graph.
  const int root = 3, row = 42;
  std::string expected_action;
  for (const auto& cells : expected_full)
    if (cells[0] == std::to_string(root) && cells[1] == std::to_string(row))
      expected_action = cells[2];
  ASSERT_FALSE(expected_action.empty());
  CliRun r = run_cli(dir_, "why " + quoted(fixtures / "gegelati_full.dot") + " --observations " +
                               quoted(observations) + " --row " + std::to_string(row) + " --root " +
                               std::to_string(root) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::to_string(parse_json_text(r.out, "stdout")["action"]["id"].get<int>()),
            expected_action);
  r = run_cli(dir_, "why " + quoted(fixtures / "gegelati_best.dot") + " --observations " +
                        quoted(observations) + " --row 3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("left out"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bid = "), std::string::npos) << r.out;
  r = run_cli(dir_, "why " + quoted(fixtures / "gegelati_best.dot") + " --observations " +
                        quoted(observations) + " --row 500");
  EXPECT_EQ(r.code, 2) << r.err;
}

// A PPO model through trace, trace --verify and why.
TEST_F(ExplainCli, PpoModelTraceVerifyAndWhy) {
  const fs::path model = fs::path(TPGX_SOURCE_DIR) / "examples/agents/ppo_static50.json";
  const fs::path ppo_trace = dir_ / "ppo_trace.json";
  CliRun r = run_cli(dir_, "trace " + quoted(model) + " --env " + quoted(env_file()) +
                               " --seed 1 -o " + quoted(ppo_trace));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(load_json_file(ppo_trace)["policy"], "ppo");
  r = run_cli(dir_, "trace --verify " + quoted(ppo_trace) + " " + quoted(model));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("identical"), std::string::npos);
  r = run_cli(dir_, "trace --verify " + quoted(ppo_trace) + " " + quoted(agent_));
  EXPECT_EQ(r.code, 2) << r.out;
  r = run_cli(dir_, "why " + quoted(ppo_trace) + " " + quoted(model) + " --step 5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json why = parse_json_text(r.out, "stdout");
  EXPECT_EQ(why["policy"], "ppo");
  EXPECT_TRUE(why["attribution"]["integrated_gradients"]["within_tolerance"]);
  EXPECT_EQ(why["attribution"]["integrated_gradients"]["values"].size(), 72u);
  EXPECT_EQ(why["attribution"]["shapley"]["values"].size(), 72u);
  EXPECT_EQ(why["answer"]["action"], why["action"]["id"]);
  r = run_cli(dir_, "why " + quoted(ppo_trace) + " " + quoted(model) + " --step 5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("completeness error"), std::string::npos) << r.out;
}

// stats' global importance, drawn by plot importance; dot's default graph and its formulas.
TEST_F(ExplainCli, ImportancePlotAndDefaultGraph) {
  const fs::path stats = dir_ / "stats.json", svg = dir_ / "importance.svg";
  // The bundled agent: its decisions read beams that see obstacles, so beams have importance.
  const fs::path bundled = fs::path(TPGX_SOURCE_DIR) / "examples/agents/static50.json";
  CliRun r = run_cli(dir_, "stats " + quoted(bundled) + " --env " + quoted(env_file()) +
                               " --seeds 0..0 -o " + quoted(stats));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("global importance"), std::string::npos) << r.out;
  const nlohmann::json doc = load_json_file(stats);
  const nlohmann::json& m = doc["importance"];
  ASSERT_TRUE(m.is_object());
  EXPECT_EQ(m["decisions"], doc["decisions"]);
  std::uint64_t tops = 0;
  for (const auto& b : m["beams"]) tops += b["top_beam_decisions"].get<std::uint64_t>();
  EXPECT_EQ(tops, m["decisions_with_players"]);
  r = run_cli(dir_, "plot importance " + quoted(stats) + " -o " + quoted(svg));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string picture = read_file(svg);
  EXPECT_EQ(picture.rfind("<svg", 0), 0u);
  EXPECT_NE(picture.find("<path"), std::string::npos);    // rose wedges
  EXPECT_NE(picture.find("<circle"), std::string::npos);  // beeswarm dots
  r = run_cli(dir_, "stats " + quoted(agent_) + " --env " + quoted(env_file()) +
                        " --seeds 0..0 --no-importance -o " + quoted(stats));
  ASSERT_EQ(r.code, 0);
  r = run_cli(dir_, "plot importance " + quoted(stats) + " -o " + quoted(svg));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("no-importance"), std::string::npos) << r.err;

  ASSERT_EQ(run_cli(dir_, trace_cmd()).code, 0);
  const fs::path small = dir_ / "small.dot", whole = dir_ / "whole.dot", formulas = dir_ / "f.dot";
  ASSERT_EQ(
      run_cli(dir_, "dot " + quoted(agent_) + " --trace " + quoted(trace_) + " -o " + quoted(small))
          .code,
      0);
  ASSERT_EQ(run_cli(dir_, "dot " + quoted(agent_) + " --whole -o " + quoted(whole)).code, 0);
  ASSERT_EQ(run_cli(dir_, "dot " + quoted(agent_) + " --formulas -o " + quoted(formulas)).code, 0);
  const auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
      ++n;
    return n;
  };
  EXPECT_LE(count(read_file(small), " -> "), count(read_file(whole), " -> "));
  EXPECT_NE(read_file(formulas).find("bid = "), std::string::npos);
}

}  // namespace
}  // namespace tpgx::explain
