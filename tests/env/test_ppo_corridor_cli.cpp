// PPO through the environment seam: `train --algo ppo` on the corridor
// (examples/envs/corridor.json) with the built tpg-explain, then eval, trace, trace --verify and
// why on the model, as on a forest model. The run is small (a few updates of a 16-unit network) so
// the test takes seconds.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "core/util/atomic_file.hpp"
#include "tests/common/cli.hpp"

namespace tpgx {
namespace {

std::string example_env(const char* name) {
  return testing::shell_word(
      (std::filesystem::path(TPGX_SOURCE_DIR) / "examples" / "envs" / name).string());
}

// 4 environments x 64 steps per update, 8 updates: 2048 steps.
constexpr const char* kConfig = R"({
  "n_steps": 64, "n_envs": 4, "batch_size": 64, "n_epochs": 2,
  "net_arch": {"pi": [16], "vf": [16]}, "eval_episodes": 5, "eval_every": 4
})";

// One scratch folder and three training runs of the same seed (t1 and again at 1 thread, t2 at
// 2), made by the first test that asks; the folder goes when the process ends.
struct Runs {
  testing::ScratchDir dir{"ppo_corridor_cli"};
  std::map<std::string, testing::CliResult> trained;
};

std::string in_scratch(const Runs& runs, const std::string& name) {
  return testing::shell_word((runs.dir / name).string());
}

const Runs& runs() {
  static Runs r;
  static const bool trained = [] {
    write_file_atomic(r.dir / "ppo.json", kConfig);
    for (const std::string run : {"t1", "t2", "again"})
      r.trained[run] = testing::run_cli(
          r.dir.path(), "train --algo ppo --env " + example_env("corridor.json") + " --config " +
                            in_scratch(r, "ppo.json") + " --steps 2048 --seed 7 --threads " +
                            (run == "t2" ? "2" : "1") + " -o " + in_scratch(r, run + ".json"));
    return true;
  }();
  (void)trained;
  return r;
}

class PpoCorridorCli : public ::testing::Test {
 protected:
  static std::string path(const std::string& name) { return in_scratch(runs(), name); }
  static std::string text(const std::string& name) { return testing::read_text(runs().dir / name); }
  static testing::CliResult cli(const std::string& args) {
    return testing::run_cli(runs().dir.path(), args);
  }
  static const testing::CliResult& trained(const char* run) { return runs().trained.at(run); }
};

TEST_F(PpoCorridorCli, TrainsTheSameModelAtOneAndTwoThreads) {
  for (const auto& [run, r] : runs().trained) ASSERT_EQ(r.code, 0) << run << ": " << r.err;
  const std::string model = text("t1.json");
  ASSERT_FALSE(model.empty());
  EXPECT_EQ(model, text("again.json")) << "the same seed gives the same file";
  EXPECT_EQ(model, text("t2.json")) << "and at 2 threads too";
}

// The checkpoint replays each corridor episode in progress: a resumed run ends with the same model.
TEST_F(PpoCorridorCli, AResumedRunEndsWithTheSameModel) {
  ASSERT_EQ(trained("t1").code, 0) << trained("t1").err;
  const std::string run = "train --algo ppo --env " + example_env("corridor.json") + " --config " +
                          path("ppo.json") + " --seed 7 --threads 1 --checkpoint " + path("ck");
  const testing::CliResult half = cli(run + " --steps 1024 -o " + path("half.json"));
  ASSERT_EQ(half.code, 0) << half.err;
  const testing::CliResult rest = cli(run + " --steps 2048 --resume -o " + path("resumed.json"));
  ASSERT_EQ(rest.code, 0) << rest.err;
  EXPECT_NE(rest.err.find("resumed from"), std::string::npos) << rest.err;
  EXPECT_EQ(text("resumed.json"), text("t1.json"));
}

TEST_F(PpoCorridorCli, TheModelNamesItsEnvironmentsKind) {
  ASSERT_EQ(trained("t1").code, 0) << trained("t1").err;
  const nlohmann::json model = nlohmann::json::parse(text("t1.json"));
  EXPECT_EQ(model["format"], "tpg-explain-ppo-model");
  EXPECT_EQ(model["provenance"]["env"]["kind"], "corridor");
  EXPECT_EQ(model["provenance"]["steps_trained"], 2048);
  // 7 beams in, 5 headings out.
  EXPECT_EQ(model["network"]["policy"]["sizes"], nlohmann::json({7, 16, 5}));
}

TEST_F(PpoCorridorCli, EvaluatesTracesVerifiesAndExplains) {
  ASSERT_EQ(trained("t1").code, 0) << trained("t1").err;
  const std::string env = " --env " + example_env("corridor.json");
  const testing::CliResult eval = cli("eval " + path("t1.json") + env + " --seeds 0..9 --json");
  ASSERT_EQ(eval.code, 0) << eval.err;
  const nlohmann::json summary = nlohmann::json::parse(eval.out);
  EXPECT_EQ(summary["episodes"].size(), 10u);
  const testing::CliResult trace =
      cli("trace " + path("t1.json") + env + " --seed 3 -o " + path("trace.json"));
  ASSERT_EQ(trace.code, 0) << trace.err;
  EXPECT_NE(text("trace.json").find("\"corridor\""), std::string::npos);
  // The same episode twice: the trace is a pure function of model, environment and seed.
  ASSERT_EQ(cli("trace " + path("t1.json") + env + " --seed 3 -o " + path("trace2.json")).code, 0);
  EXPECT_EQ(text("trace.json"), text("trace2.json"));
  const testing::CliResult verify =
      cli("trace --verify " + path("trace.json") + " " + path("t1.json"));
  EXPECT_EQ(verify.code, 0) << verify.out << verify.err;
  EXPECT_NE(verify.out.find("identical"), std::string::npos) << verify.out;
  const testing::CliResult why =
      cli("why " + path("trace.json") + " " + path("t1.json") + " --json");
  ASSERT_EQ(why.code, 0) << why.err;
  EXPECT_TRUE(nlohmann::json::parse(why.out).contains("answer")) << why.out;
}

TEST_F(PpoCorridorCli, AModelOfOneEnvironmentIsRefusedInAnother) {
  ASSERT_EQ(trained("t1").code, 0) << trained("t1").err;
  // The corridor model reads 7 beams; the forest has 72.
  const testing::CliResult eval =
      cli("eval " + path("t1.json") + " --env " + example_env("static50.json") + " --seeds 0..1");
  EXPECT_EQ(eval.code, 2) << eval.out << eval.err;
  EXPECT_NE(eval.err.find("7"), std::string::npos) << eval.err;
  const testing::CliResult trace =
      cli("trace " + path("t1.json") + " --env " + example_env("static50.json") + " --seed 1 -o " +
          path("x.json"));
  EXPECT_EQ(trace.code, 2) << trace.err;
}

TEST_F(PpoCorridorCli, ForestOnlyFeaturesSaySo) {
  ASSERT_EQ(trained("t1").code, 0) << trained("t1").err;
  // The PPO report draws the forest's trajectory picture.
  const testing::CliResult report =
      cli("report " + path("t1.json") + " --env " + example_env("corridor.json") + " --seed 3 -o " +
          path("report"));
  EXPECT_EQ(report.code, 2) << report.err;
  EXPECT_NE(report.err.find("drone-forest"), std::string::npos) << report.err;
}

}  // namespace
}  // namespace tpgx
