// An agent trained with previous_scan (examples/envs/dynamic_previous_scan.json: 144 inputs, the
// scan and the scan before it) through every command, with the built tpg-explain: train, eval
// (with sensor noise too), trace, trace --verify, why, stats, prune --tier exact (the same
// decisions), report and codegen --verify-episodes; the agent is refused in the plain forest.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "tests/forest/example_env_agent_suite.hpp"

namespace tpgx {
namespace {

using testing::CliResult;

class PreviousScanCli : public testing::ExampleEnvAgentSuite<PreviousScanCli> {
 public:
  static constexpr const char* kEnvFile = "dynamic_previous_scan.json";
  static constexpr const char* kScratch = "previous_scan_cli";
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
  expect_stats_prune_report_codegen("previous scan");
}

TEST_F(PreviousScanCli, IsRefusedInTheForestOfOneScan) { expect_refused_in_plain_forest(144); }

}  // namespace
}  // namespace tpgx
