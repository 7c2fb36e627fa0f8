// A run with the tpg-explain params key "instructions" (the study's 11 and min) through every
// command, with the built tpg-explain: the agent's instruction set holds min and its programs use
// it; trace --verify, why, prune --tier exact (the same decisions), codegen --verify-episodes and
// robustness work on it; GEGELATI export refuses it, naming the set.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "tests/forest/example_env_agent_suite.hpp"

namespace tpgx {
namespace {

using testing::CliResult;

class InstructionsCli : public testing::TrainedAgentSuite<InstructionsCli> {
 protected:
  static void SetUpTestSuite() {
    nlohmann::json params = nlohmann::json::parse(testing::small_run_params(12, 60, 300, 3));
    params["instructions"] = {"minus", "add", "mult", "div", "max",  "exp",
                              "ln",    "cos", "sin",  "tan", "relu", "min"};
    train_once("instructions_cli", params.dump(), "--env " + env() + " --seed 4 --threads 2");
  }
  static std::string env() { return testing::example_env_file("dynamic.json"); }
  static nlohmann::json eval_json(const std::string& agent) {
    const CliResult r = cli("eval " + path(agent) + " --env " + env() + " --seeds 0..9 --json");
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? json_of(r) : nlohmann::json();
  }
};

TEST_F(InstructionsCli, TheAgentCarriesTheSetAndUsesMin) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const nlohmann::json agent = nlohmann::json::parse(testing::read_text(*scratch_ / "agent.json"));
  ASSERT_EQ(agent["instruction_set"].size(), 12u);
  EXPECT_EQ(agent["instruction_set"][11], "min");
  EXPECT_EQ(agent["provenance"]["params"]["instructions"][11], "min");
  // Some line of some program is a min (index 11): the set is really drawn from.
  int min_lines = 0;
  for (const nlohmann::json& p : agent["programs"])
    for (const nlohmann::json& l : p["lines"]) min_lines += l[0] == 11;
  EXPECT_GT(min_lines, 0) << agent["programs"].dump().substr(0, 400);
}

TEST_F(InstructionsCli, TracesVerifiesPrunesAndGeneratesC) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  ASSERT_EQ(
      cli("trace " + path("agent.json") + " --env " + env() + " --seed 5 -o " + path("trace.json"))
          .code,
      0);
  const CliResult verify = cli("trace --verify " + path("trace.json") + " " + path("agent.json"));
  EXPECT_EQ(verify.code, 0) << verify.err << verify.out;
  const CliResult why = cli("why " + path("trace.json") + " " + path("agent.json"));
  EXPECT_EQ(why.code, 0) << why.err;
  const CliResult exact = cli("prune " + path("agent.json") + " -o " + path("exact.json"));
  ASSERT_EQ(exact.code, 0) << exact.err;
  EXPECT_EQ(eval_json("exact.json")["episodes"], eval_json("agent.json")["episodes"]);
  const CliResult codegen = cli("codegen " + path("agent.json") + " -o " + path("c") +
                                " --verify-episodes 0..2 --env " + env());
  EXPECT_EQ(codegen.code, 0) << codegen.err << codegen.out;
  const CliResult certify = cli("robustness " + path("trace.json") + " " + path("agent.json"));
  EXPECT_EQ(certify.code, 0) << certify.err;
}

TEST_F(InstructionsCli, GegelatiExportRefusesTheSet) {
  ASSERT_EQ(trained_.code, 0) << trained_.err;
  const CliResult r = cli("export " + path("agent.json") + " -o " + path("agent.dot"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("this agent's is: minus, add"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("relu, min"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace tpgx
