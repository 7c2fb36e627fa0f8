// The trace, stats and why commands, run through the built tpg-explain.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/tpg/agent_file.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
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
  doc["steps"][0]["observation"][5] = 0.123;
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

}  // namespace
}  // namespace tpgx::explain
