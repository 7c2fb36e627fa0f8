// The drone forest's left-right mirror (pMirrorEdge): beams reflected about the forward beam, in
// the previous scan too, left and right swapped at the same speed; both maps are involutions;
// no mirror with sector minima, an odd beam count or the corridor. A run with the key trains,
// and an environment without a mirror is refused naming the params field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/corridor/config.hpp"
#include "core/forest/actions.hpp"
#include "core/train/environment_mirror.hpp"
#include "tests/common/cli.hpp"

namespace tpgx::train {
namespace {

TEST(EnvironmentMirror, ForestBeamsAndActions) {
  forest::ForestConfig c;
  c.previous_scan = true;
  const auto m = environment_mirror(env::EnvConfig(c));
  ASSERT_TRUE(m.has_value());
  ASSERT_EQ(m->input.size(), 144u);
  EXPECT_EQ(m->input[18], 18u);  // forward
  EXPECT_EQ(m->input[54], 54u);  // back
  EXPECT_EQ(m->input[0], 36u);   // right <-> left
  EXPECT_EQ(m->input[9], 27u);   // fwd-right <-> fwd-left
  EXPECT_EQ(m->input[72 + 9], 72u + 27u);
  for (std::uint32_t i = 0; i < 144; ++i) EXPECT_EQ(m->input[m->input[i]], i);
  ASSERT_EQ(m->action.size(), 40u);
  for (std::uint32_t a = 0; a < 40; ++a) {
    EXPECT_EQ(m->action[m->action[a]], a);
    const std::string label = forest::action_label(c, static_cast<int>(a));
    std::string mirrored = label;
    if (label.rfind("left", 0) == 0) mirrored = "right" + label.substr(4);
    if (label.rfind("right", 0) == 0) mirrored = "left" + label.substr(5);
    EXPECT_EQ(forest::action_label(c, static_cast<int>(m->action[a])), mirrored) << label;
  }
}

TEST(EnvironmentMirror, NoneWhereTheInputsAreNotSymmetric) {
  forest::ForestConfig c;
  c.lidar_sector_minima = 12;
  EXPECT_FALSE(environment_mirror(env::EnvConfig(c)).has_value());
  c.lidar_sector_minima = 0;
  c.n_lidar_beams = 71;
  EXPECT_FALSE(environment_mirror(env::EnvConfig(c)).has_value());
  EXPECT_FALSE(environment_mirror(env::EnvConfig(corridor::CorridorConfig{})).has_value());
}

TEST(EnvironmentMirror, TrainRunsWithTheKeyAndRefusesAnEnvironmentWithoutAMirror) {
  testing::ScratchDir dir("environment_mirror");
  const std::string envs = std::string(TPGX_SOURCE_DIR) + "/examples/envs/";
  const std::string params = (dir / "params.json").string();
  {
    std::ofstream out(params);
    out << R"({"nbGenerations": 3, "maxNbActionsPerEval": 200, "pMirrorEdge": 0.5,
               "mutation": {"tpg": {"nbRoots": 30}, "prog": {"maxProgramSize": 10}}})";
  }
  const auto run = [&](const std::string& env) {
    return testing::run_cli(dir.path(), "train --env " + testing::shell_word(envs + env) +
                                            " --params " + testing::shell_word(params) +
                                            " --seed 2 --threads 2 -o " +
                                            testing::shell_word((dir / "agent.json").string()));
  };
  const testing::CliResult ok = run("dynamic.json");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const nlohmann::json agent = nlohmann::json::parse(testing::read_text(dir / "agent.json"));
  EXPECT_EQ(agent["provenance"]["params"]["pMirrorEdge"], 0.5);
  std::filesystem::remove(dir / "agent.json");
  const testing::CliResult refused = run("dynamic_sectors.json");
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("params.json: field 'pMirrorEdge': the environment"),
            std::string::npos)
      << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "agent.json"));
}

}  // namespace
}  // namespace tpgx::train
