// An agent trained with previous_scan (examples/envs/dynamic_previous_scan.json: 144 inputs, the
// scan and the scan before it) through every command, with the built tpg-explain: train, eval
// (with sensor noise too), trace, trace --verify, why, stats, prune --tier exact (the same
// decisions), report and codegen --verify-episodes; the agent is refused in the plain forest.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/common/cli.hpp"
#include "tests/common/trained_agent_suite.hpp"

namespace tpgx {
namespace {

using testing::CliResult;

// An example environment config, as one shell word.
std::string env_file(const std::string& name) {
  const std::filesystem::path file = std::filesystem::path(TPGX_SOURCE_DIR) / "examples" / "envs";
  return testing::shell_word((file / name).string());
}


class PreviousScanCli : public testing::TrainedAgentSuite<PreviousScanCli> {
 protected:
  static void SetUpTestSuite() {
    // A couple of seconds: 12 generations of 60 roots, episodes of at most 300 steps.
    train_once("previous_scan_cli", testing::small_run_params(12, 60, 300, 3),
               "--env " + env() + " --seed 4 --threads 2");
  }
  static std::string env() { return env_file("dynamic_previous_scan.json"); }
  static nlohmann::json eval_json(const std::string& agent, const std::string& extra = "") {
    const CliResult r = cli("eval " + path(agent) + " --env " + env() + " --seeds 0..9 --json" +
                            extra);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? json_of(r) : nlohmann::json();
  }
};

TEST_F(PreviousScanCli, TrainsAnAgentOfTwiceTheBeams) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const nlohmann::json agent = nlohmann::json::parse(testing::read_text(*scratch_ / "agent.json"));
  EXPECT_EQ(agent["observation_size"], 144);
  EXPECT_EQ(agent["provenance"]["environment"]["previous_scan"], true);
  EXPECT_EQ(eval_json("agent.json")["episodes"].size(), 10u);
  // Noise perturbs the scans, and the previous one with them.
  EXPECT_NE(eval_json("agent.json", " --lidar-noise 0.3")["episodes"],
            eval_json("agent.json")["episodes"]);
}

TEST_F(PreviousScanCli, TracesVerifiesAndExplains) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const CliResult trace =
      cli("trace " + path("agent.json") + " --env " + env() + " --seed 5 -o " + path("trace.json"));
  ASSERT_EQ(trace.code, 0) << trace.err;
  const nlohmann::json t = nlohmann::json::parse(testing::read_text(*scratch_ / "trace.json"));
  EXPECT_EQ(t["observation_size"], 144);
  EXPECT_EQ(t["env"]["previous_scan"], true);
  // Each row's distances: the scan, then the row before's scan (the first row repeats its own).
  const nlohmann::json& steps = t["steps"];
  ASSERT_GT(steps.size(), 2u);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const nlohmann::json& d = steps[k]["distances"];
    ASSERT_EQ(d.size(), 144u);
    const nlohmann::json& before = steps[k == 0 ? 0 : k - 1]["distances"];
    for (std::size_t i = 0; i < 72; ++i) ASSERT_EQ(d[72 + i], before[i]) << "step " << k;
  }
  const CliResult verify = cli("trace --verify " + path("trace.json") + " " + path("agent.json"));
  EXPECT_EQ(verify.code, 0) << verify.err << verify.out;
  const CliResult why = cli("why " + path("trace.json") + " " + path("agent.json") + " --json");
  ASSERT_EQ(why.code, 0) << why.err;
  EXPECT_FALSE(json_of(why).empty());
  const CliResult text = cli("why " + path("trace.json") + " " + path("agent.json"));
  ASSERT_EQ(text.code, 0) << text.err;
}

TEST_F(PreviousScanCli, StatsPruneReportAndCodegen) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const CliResult stats =
      cli("stats " + path("agent.json") + " --env " + env() + " --seeds 0..4 --json");
  ASSERT_EQ(stats.code, 0) << stats.err;
  EXPECT_EQ(json_of(stats)["episodes"], 5);
  const CliResult exact = cli("prune " + path("agent.json") + " -o " + path("exact.json"));
  ASSERT_EQ(exact.code, 0) << exact.err;
  EXPECT_EQ(eval_json("exact.json")["episodes"], eval_json("agent.json")["episodes"]);
  const CliResult report =
      cli("report " + path("agent.json") + " --env " + env() + " --seed 5 -o " + path("report"));
  ASSERT_EQ(report.code, 0) << report.err;
  const std::string data = testing::read_text(*scratch_ / "report" / "index.html");
  EXPECT_NE(data.find("previous scan"), std::string::npos);  // the second scan's input names
  const CliResult codegen = cli("codegen " + path("agent.json") + " -o " + path("c") +
                                " --verify-episodes 0..1 --env " + env());
  EXPECT_EQ(codegen.code, 0) << codegen.err << codegen.out;
}

TEST_F(PreviousScanCli, IsRefusedInTheForestOfOneScan) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const CliResult misfit = cli("trace " + path("agent.json") + " --env " +
                               env_file("dynamic.json") + " --seed 1 -o " + path("misfit.json"));
  EXPECT_EQ(misfit.code, 2);
  EXPECT_NE(misfit.err.find("reads 144 inputs but the environment has 72 LiDAR beams"),
            std::string::npos)
      << misfit.err;
}

}  // namespace
}  // namespace tpgx
