#pragma once
// A TrainedAgentSuite on one of examples/envs (the observation variants' end-to-end tests): the
// agent is trained for a couple of seconds on Suite::kEnvFile (12 generations of 60 roots,
// episodes of at most 300 steps) in the scratch folder Suite::kScratch.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/common/cli.hpp"
#include "tests/common/trained_agent_suite.hpp"

namespace tpgx::testing {

// An example environment config, as one shell word.
inline std::string example_env_file(const std::string& name) {
  const std::filesystem::path file = std::filesystem::path(TPGX_SOURCE_DIR) / "examples" / "envs";
  return shell_word((file / name).string());
}

template <class Suite>
class ExampleEnvAgentSuite : public TrainedAgentSuite<Suite> {
 protected:
  using Base = TrainedAgentSuite<Suite>;
  static void SetUpTestSuite() {
    Base::train_once(Suite::kScratch, small_run_params(12, 60, 300, 3),
                     "--env " + env() + " --seed 4 --threads 2");
  }
  static std::string env() { return example_env_file(Suite::kEnvFile); }
  // `eval --json` of a file in the scratch folder on forests 0..9 of the suite's environment.
  static nlohmann::json eval_json(const std::string& agent, const std::string& extra = "") {
    const CliResult r =
        Base::cli("eval " + Base::path(agent) + " --env " + env() + " --seeds 0..9 --json" + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? Base::json_of(r) : nlohmann::json();
  }
  // stats, prune (exact: the same episodes), report (its page holds `input_name`, a name only
  // this observation's inputs have) and codegen --verify-episodes on the suite's agent.
  static void expect_stats_prune_report_codegen(const std::string& input_name) {
    ASSERT_EQ(Base::trained_.code, 0) << Base::trained_.err;
    const CliResult stats =
        Base::cli("stats " + Base::path("agent.json") + " --env " + env() + " --seeds 0..4 --json");
    ASSERT_EQ(stats.code, 0) << stats.err;
    EXPECT_EQ(Base::json_of(stats)["episodes"], 5);
    const CliResult exact =
        Base::cli("prune " + Base::path("agent.json") + " -o " + Base::path("exact.json"));
    ASSERT_EQ(exact.code, 0) << exact.err;
    EXPECT_EQ(eval_json("exact.json")["episodes"], eval_json("agent.json")["episodes"]);
    const CliResult report = Base::cli("report " + Base::path("agent.json") + " --env " + env() +
                                       " --seed 5 -o " + Base::path("report"));
    ASSERT_EQ(report.code, 0) << report.err;
    const std::string page = read_text(*Base::scratch_ / "report" / "index.html");
    EXPECT_NE(page.find(input_name), std::string::npos) << input_name;
    const CliResult codegen = Base::cli("codegen " + Base::path("agent.json") + " -o " +
                                        Base::path("c") + " --verify-episodes 0..1 --env " + env());
    EXPECT_EQ(codegen.code, 0) << codegen.err << codegen.out;
  }
  // The agent, which reads `inputs` values, is refused in the plain dynamic forest (72 beams).
  static void expect_refused_in_plain_forest(int inputs) {
    ASSERT_EQ(Base::trained_.code, 0) << Base::trained_.err;
    const CliResult misfit =
        Base::cli("trace " + Base::path("agent.json") + " --env " +
                  example_env_file("dynamic.json") + " --seed 1 -o " + Base::path("misfit.json"));
    EXPECT_EQ(misfit.code, 2);
    const std::string expected =
        "reads " + std::to_string(inputs) + " inputs but the environment has 72 LiDAR beams";
    EXPECT_NE(misfit.err.find(expected), std::string::npos) << misfit.err;
  }
};

}  // namespace tpgx::testing
