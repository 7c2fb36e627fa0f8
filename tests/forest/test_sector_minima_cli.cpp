// An agent trained with sector minima (examples/envs/dynamic_sectors.json: 72 beams, then 12
// sector minima) through every command, with the built tpg-explain: train, eval (with sensor
// noise too), trace (the recorded distances hold the minima), trace --verify, why, stats, prune
// --tier exact (the same decisions), report and codegen --verify-episodes; the agent is refused
// in the plain forest.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/forest/example_env_agent_suite.hpp"

namespace tpgx {
namespace {

using testing::CliResult;

class SectorMinimaCli : public testing::ExampleEnvAgentSuite<SectorMinimaCli> {
 public:
  static constexpr const char* kEnvFile = "dynamic_sectors.json";
  static constexpr const char* kScratch = "sector_minima_cli";
};

TEST_F(SectorMinimaCli, TrainsAnAgentThatReadsTheSectors) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const nlohmann::json agent = nlohmann::json::parse(testing::read_text(*scratch_ / "agent.json"));
  EXPECT_EQ(agent["observation_size"], 84);
  EXPECT_EQ(agent["provenance"]["environment"]["lidar_sector_minima"], 12);
  EXPECT_EQ(eval_json("agent.json")["episodes"].size(), 10u);
  EXPECT_NE(eval_json("agent.json", " --lidar-noise 0.3")["episodes"],
            eval_json("agent.json")["episodes"]);
}

TEST_F(SectorMinimaCli, TracesVerifiesAndExplains) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const CliResult trace =
      cli("trace " + path("agent.json") + " --env " + env() + " --seed 5 -o " + path("trace.json"));
  ASSERT_EQ(trace.code, 0) << trace.err;
  const nlohmann::json t = nlohmann::json::parse(testing::read_text(*scratch_ / "trace.json"));
  EXPECT_EQ(t["observation_size"], 84);
  // Each row's distances: the scan, then the minimum of each sector of 6 beams.
  const nlohmann::json& steps = t["steps"];
  ASSERT_GT(steps.size(), 2u);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const nlohmann::json& d = steps[k]["distances"];
    ASSERT_EQ(d.size(), 84u);
    for (std::size_t s = 0; s < 12; ++s) {
      double m = d[6 * s].get<double>();
      for (std::size_t i = 6 * s + 1; i < 6 * s + 6; ++i) m = std::min(m, d[i].get<double>());
      ASSERT_EQ(d[72 + s].get<double>(), m) << "step " << k << " sector " << s;
    }
  }
  const CliResult verify = cli("trace --verify " + path("trace.json") + " " + path("agent.json"));
  EXPECT_EQ(verify.code, 0) << verify.err << verify.out;
  const CliResult why = cli("why " + path("trace.json") + " " + path("agent.json") + " --json");
  ASSERT_EQ(why.code, 0) << why.err;
  EXPECT_FALSE(json_of(why).empty());
}

TEST_F(SectorMinimaCli, StatsPruneReportAndCodegen) {
  expect_stats_prune_report_codegen("min of b18..b23");
}

TEST_F(SectorMinimaCli, IsRefusedInTheForestWithoutSectors) { expect_refused_in_plain_forest(84); }

}  // namespace
}  // namespace tpgx
