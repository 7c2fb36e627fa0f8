// train::load_forest_agent: a GEGELATI .dot agent gets the forest's action labels, anything else
// is read as an agent file, and a bad path is a ConfigError naming it.
#include <gtest/gtest.h>

#include "core/forest/actions.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/train/agent_loading.hpp"
#include "core/util/json_config.hpp"
#include "tests/common/fixtures.hpp"

namespace tpgx::train {
namespace {

TEST(AgentLoading, DotAgentsGetTheForestsActionLabels) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const auto path = tpgx::testing::gegelati_fixture_dir() / "gegelati_best.dot";
  const tpg::Agent agent = load_forest_agent(path);
  EXPECT_TRUE(agent.same_graph(import_gegelati_forest_agent(path)));
  const forest::ForestConfig config;
  ASSERT_FALSE(agent.actions.empty());
  for (const tpg::ActionVertex& action : agent.actions)
    EXPECT_EQ(action.label, forest::action_label(config, action.id));
  // The plain import labels actions with their ids: the relabelling is what this layer adds.
  EXPECT_NE(agent.actions.front().label, std::to_string(agent.actions.front().id));
}

TEST(AgentLoading, JsonAgentsAreReadAsTheyAre) {
  const auto path = std::filesystem::path(TPGX_SOURCE_DIR) / "examples/agents/static50.json";
  const tpg::Agent agent = load_forest_agent(path);
  EXPECT_EQ(tpg::agent_hash(agent), tpg::agent_hash(tpg::load_agent(path)));
}

TEST(AgentLoading, MissingFilesNameThemselves) {
  for (const char* name : {"no_such_agent.json", "no_such_agent.dot"}) {
    try {
      load_forest_agent(name);
      FAIL() << name << " loaded";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tpgx::train
