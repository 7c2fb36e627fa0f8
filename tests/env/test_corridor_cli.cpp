// The corridor through every command of the environment seam, with the built tpg-explain:
// train, eval, trace, trace --verify, stats, why, prune, dot and report take
// examples/envs/corridor.json exactly as they take a forest config.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/common/cli.hpp"
#include "tests/common/trained_agent_suite.hpp"

namespace tpgx {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::run_cli;
using testing::shell_word;

std::string corridor() {
  return shell_word((fs::path(TPGX_SOURCE_DIR) / "examples" / "envs" / "corridor.json").string());
}


class CorridorCli : public testing::TrainedAgentSuite<CorridorCli> {
 protected:
  static void SetUpTestSuite() {
    // A small run: 40 generations of 100 roots train in about a second.
    train_once("corridor_cli", testing::small_run_params(40, 100, 60, 5),
               "--env " + corridor() + " --seed 3 --threads 2");
  }
};

TEST_F(CorridorCli, TrainsAnAgentThatReachesTheGoal) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const CliResult eval =
      cli("eval " + path("agent.json") + " --env " + corridor() + " --seeds 0..49 --json");
  ASSERT_EQ(eval.code, 0) << eval.err;
  const nlohmann::json j = json_of(eval);
  // Straight ahead reaches the goal on about 1 seed in 10 (three pillars to miss): the trained
  // agent steers round them on most.
  EXPECT_GT(j["goals"].get<int>(), 25);
  EXPECT_EQ(j["episodes"].size(), 50u);
  EXPECT_GT(j["mean_final_y"].get<double>(), 0);
  // The agent file records the environment it was trained in, with its kind.
  const nlohmann::json agent = nlohmann::json::parse(testing::read_text(*scratch_ / "agent.json"));
  EXPECT_NE(agent.dump().find("\"corridor\""), std::string::npos);
}

TEST_F(CorridorCli, TracesVerifiesAndExplains) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const CliResult trace = cli("trace " + path("agent.json") + " --env " + corridor() +
                              " --seed 5 -o " + path("trace.json"));
  ASSERT_EQ(trace.code, 0) << trace.err;
  const CliResult verify = cli("trace --verify " + path("trace.json") + " " + path("agent.json"));
  EXPECT_EQ(verify.code, 0) << verify.err << verify.out;
  const nlohmann::json header =
      nlohmann::json::parse(testing::read_text(*scratch_ / "trace.json"))["env"];
  EXPECT_EQ(header["kind"], "corridor");
  const CliResult why = cli("why " + path("trace.json") + " " + path("agent.json") + " --json");
  ASSERT_EQ(why.code, 0) << why.err;
  EXPECT_FALSE(json_of(why).empty());
  const CliResult text = cli("why " + path("trace.json") + " " + path("agent.json"));
  ASSERT_EQ(text.code, 0) << text.err;
  // Corridor action labels and beam directions, not the forest's.
  EXPECT_TRUE(text.out.find("\"fwd\"") != std::string::npos ||
              text.out.find(" deg\"") != std::string::npos)
      << text.out;
  EXPECT_EQ(text.out.find("m/s\""), std::string::npos) << text.out;
}

TEST_F(CorridorCli, StatsPruneDotAndReport) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const CliResult stats = cli("stats " + path("agent.json") + " --env " + corridor() +
                              " --seeds 0..19 --json -o " + path("stats.json"));
  ASSERT_EQ(stats.code, 0) << stats.err;
  const nlohmann::json s = json_of(stats);
  EXPECT_EQ(s["episodes"], 20);
  EXPECT_EQ(s["env"]["kind"], "corridor");
  const CliResult exact = cli("prune " + path("agent.json") + " -o " + path("exact.json"));
  EXPECT_EQ(exact.code, 0) << exact.err;
  const CliResult verified =
      cli("prune " + path("agent.json") + " --tier verified --env " + corridor() +
          " --corpus-seeds 0..19 --verify-seeds 20..39 -o " + path("verified.json"));
  EXPECT_EQ(verified.code, 0) << verified.err;
  // Each test runs as a process of its own: trace here what dot highlights.
  ASSERT_EQ(cli("trace " + path("agent.json") + " --env " + corridor() + " --seed 2 -o " +
                path("dot_trace.json"))
                .code,
            0);
  const CliResult dot = cli("dot " + path("agent.json") + " --trace " + path("dot_trace.json") +
                            " -o " + path("graph.dot"));
  EXPECT_EQ(dot.code, 0) << dot.err;
  EXPECT_TRUE(fs::exists(*scratch_ / "graph.dot"));
  const CliResult report = cli("report " + path("agent.json") + " --env " + corridor() +
                               " --seed 5 -o " + path("report"));
  ASSERT_EQ(report.code, 0) << report.err;
  EXPECT_TRUE(fs::exists(*scratch_ / "report" / "index.html"));
  EXPECT_FALSE(fs::exists(*scratch_ / "report" / "trajectory.png"));  // the forest's picture
}

// PPO on the corridor: tests/env/test_ppo_corridor_cli.cpp.
TEST_F(CorridorCli, AnAgentOfOneEnvironmentIsRefusedInAnother) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const CliResult misfit =
      cli("trace " + path("agent.json") + " --env " +
          shell_word((fs::path(TPGX_SOURCE_DIR) / "examples" / "envs" / "static50.json").string()) +
          " --seed 1 -o " + path("misfit.json"));
  EXPECT_EQ(misfit.code, 2);
  EXPECT_NE(misfit.err.find("72 LiDAR beams"), std::string::npos) << misfit.err;
}

}  // namespace
}  // namespace tpgx
