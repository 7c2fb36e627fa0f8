// whatif, robustness, why's certified radius, eval --lidar-noise and plot noise, run through the
// built tpg-explain.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/tpg/agent_file.hpp"
#include "core/util/json_config.hpp"
#include "explain/trace.hpp"
#include "explain/trace_json.hpp"
#include "tests/common/cli.hpp"
#include "tests/explain/explain_testing.hpp"

namespace tpgx::explain {
namespace {

namespace fs = std::filesystem;
using tpgx::testing::run_cli;
using tpgx::testing::shell_word;

fs::path example(const std::string& path) { return fs::path(TPGX_SOURCE_DIR) / "examples" / path; }
std::string word(const fs::path& p) { return shell_word(p.string()); }

class WhatifCli : public ::testing::Test {
 protected:
  void SetUp() override {
    tpg::save_agent(explain_test::random_agent(4), agent_);
    save_trace(trace_episode(tpg::load_agent(agent_), explain_test::study_forest(), 3, 0), trace_);
  }
  tpgx::testing::ScratchDir dir_{"whatif_cli"};
  fs::path agent_ = dir_ / "agent.json", trace_ = dir_ / "trace.json";
};

TEST_F(WhatifCli, WhatifTextJsonAndFileAgreeAtAnyThreadCount) {
  const fs::path out1 = dir_ / "w1.json", out2 = dir_ / "w2.json";
  auto r = run_cli(dir_.path(), "whatif " + word(trace_) + " " + word(agent_) +
                                    " --steps 0..30 --threads 1 -o " + word(out1));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("critical steps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("point of no return"), std::string::npos) << r.out;
  r = run_cli(dir_.path(), "whatif " + word(trace_) + " " + word(agent_) +
                               " --steps 0..30 --threads 2 --quiet --json -o " + word(out2));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const nlohmann::json a = load_json_file(out1), b = load_json_file(out2);
  EXPECT_EQ(a, b);
  EXPECT_EQ(nlohmann::json::parse(r.out), b);
  EXPECT_EQ(a["format"], "tpg-explain-whatif");
  // A range past the trace's end is clipped to it.
  const std::size_t steps = load_trace(trace_).steps.size();
  EXPECT_EQ(a["steps"].size(), std::min<std::size_t>(31, steps));
  EXPECT_EQ(a["last_step"], std::min<std::size_t>(30, steps - 1));
  EXPECT_EQ(a["steps"][0]["alternatives"].size(), 40u);
}

TEST_F(WhatifCli, BadInputIsExitStatus2) {
  tpg::save_agent(explain_test::random_agent(5), dir_ / "other.json");
  for (const std::string& args :
       {"whatif " + word(trace_) + " " + word(dir_ / "other.json"),
        "whatif " + word(trace_) + " " + word(agent_) + " --hold 0",
        "whatif " + word(trace_) + " " + word(agent_) + " --steps 5000..6000",
        "robustness " + word(dir_ / "missing.json") + " " + word(agent_)}) {
    const auto r = run_cli(dir_.path(), args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out << r.err;
  }
}

TEST_F(WhatifCli, RobustnessAndWhyReportCertifiedRadii) {
  const fs::path out = dir_ / "robustness.json";
  auto r =
      run_cli(dir_.path(), "robustness " + word(trace_) + " " + word(agent_) + " -o " + word(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("least robust steps"), std::string::npos) << r.out;
  const nlohmann::json doc = load_json_file(out);
  EXPECT_EQ(doc["format"], "tpg-explain-robustness");
  const std::size_t step = doc["least_robust"][0]["step"];
  r = run_cli(dir_.path(), "why " + word(trace_) + " " + word(agent_) + " --step " +
                               std::to_string(step) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json why = nlohmann::json::parse(r.out);
  EXPECT_EQ(why["certified_radius"]["radius"], doc["radii"][step]);
  r = run_cli(dir_.path(), "why " + word(trace_) + " " + word(agent_));
  EXPECT_NE(r.out.find("certified radius"), std::string::npos) << r.out;
}

// --lidar-noise: the same figures at any thread count and on every run; sigma 0 is no noise.
TEST(EvalNoiseCli, DeterministicPerSeedAndZeroIsNoNoise) {
  tpgx::testing::ScratchDir dir("eval_noise_cli");
  // The bundled dynamic agent on ten moving forests, where noise changes the outcomes.
  const std::string base = "eval " + word(example("agents/dynamic.json")) + " --env " +
                           word(example("envs/dynamic.json")) + " --seeds 0..9 --json";
  auto episodes = [&](const std::string& args) {
    const auto r = run_cli(dir.path(), base + " " + args);
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out)["episodes"];
  };
  const auto noisy1 = episodes("--lidar-noise 0.2 --dropout 0.05 --threads 1");
  EXPECT_EQ(noisy1, episodes("--lidar-noise 0.2 --dropout 0.05 --threads 2"));
  EXPECT_NE(noisy1, episodes("--lidar-noise 0.2 --dropout 0.05 --noise-seed 1 --threads 2"));
  const auto clean = episodes("--threads 2");
  EXPECT_EQ(clean, episodes("--lidar-noise 0 --dropout 0 --threads 2"));
  EXPECT_NE(clean, noisy1);
  for (const char* bad : {"--lidar-noise -1", "--dropout 2", "--lidar-noise nan"})
    EXPECT_EQ(run_cli(dir.path(), base + " " + std::string(bad)).code, 2) << bad;
}

TEST(PlotNoiseCli, WritesTheChartAndTheFigures) {
  tpgx::testing::ScratchDir dir("plot_noise_cli");
  const fs::path svg = dir / "noise.svg", json = dir / "noise.json";
  const auto r = run_cli(dir.path(), "plot noise s50=" + word(example("agents/static50.json")) +
                                         ":" + word(example("envs/static50.json")) +
                                         " --sigma 0,0.5 --seeds 0..4 --threads 2 -o " + word(svg) +
                                         " --json " + word(json));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(tpgx::testing::read_text(svg).find("<svg"), std::string::npos);
  const nlohmann::json doc = load_json_file(json);
  ASSERT_EQ(doc["series"].size(), 1u);
  EXPECT_EQ(doc["series"][0]["points"].size(), 2u);
  EXPECT_NE(r.out.find("| sigma (m) | s50 (TPG) |"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli(dir.path(), "plot noise nocolon.json -o " + word(svg)).code, 2);
}

}  // namespace
}  // namespace tpgx::explain
