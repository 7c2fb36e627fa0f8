// A stats document read back (explain/stats_file): the win counts that were written, and a
// clear error (file and field named) for every way the document can disagree with the agent.
#include <gtest/gtest.h>

#include <string>

#include "core/tpg/agent_file.hpp"
#include "core/util/json_config.hpp"
#include "explain/stats.hpp"
#include "explain/stats_file.hpp"
#include "tests/explain/explain_testing.hpp"

namespace tpgx::explain {
namespace {

using explain_test::study_forest;

struct Written {
  tpg::Agent agent;
  UsageStats stats;
  nlohmann::json doc;
};

Written written() {
  Written w{
      tpg::load_agent(std::string(TPGX_SOURCE_DIR) + "/examples/agents/static50.json"), {}, {}};
  w.stats = collect_stats(w.agent, study_forest(), SeedRange{0, 9}, 0);
  w.doc = nlohmann::json::parse(stats_to_json(w.agent, w.stats).dump());
  return w;
}

std::string error_of(const nlohmann::json& doc, const tpg::Agent& agent) {
  try {
    stats_edge_wins_from_json(doc, "s.json", agent);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(StatsFile, ReadsBackTheWinCountsThatWereWritten) {
  const Written w = written();
  const StatsEdgeWins back = stats_edge_wins_from_json(w.doc, "s.json", w.agent);
  EXPECT_EQ(back.root, 0u);
  ASSERT_EQ(back.wins.size(), w.agent.teams.size());
  std::uint64_t total = 0;
  for (std::uint32_t t = 0; t < w.agent.teams.size(); ++t) {
    ASSERT_EQ(back.wins[t].size(), w.agent.teams[t].edges.size());
    for (std::uint32_t k = 0; k < back.wins[t].size(); ++k) {
      EXPECT_EQ(back.wins[t][k], w.stats.edge_wins[w.stats.edge_first[t] + k]);
      total += back.wins[t][k];
    }
  }
  EXPECT_GT(total, 0u);
}

TEST(StatsFile, EveryDisagreementNamesTheField) {
  const Written w = written();
  auto changed = [&](auto edit) {
    nlohmann::json d = w.doc;
    edit(d);
    return error_of(d, w.agent);
  };
  EXPECT_EQ(changed([](auto& d) { d["format"] = "tpg-explain-trace"; }),
            "s.json: field 'format': not a tpg-explain-stats document");
  EXPECT_EQ(changed([](auto& d) { d["version"] = 2; }),
            "s.json: field 'version': must be in [1, 1], found 2");
  EXPECT_EQ(changed([](auto& d) { d.erase("agent_hash"); }), "s.json: field 'agent_hash': missing");
  EXPECT_NE(changed([](auto& d) { d["agent_hash"] = "00"; }).find("another agent (hash 00)"),
            std::string::npos);
  EXPECT_EQ(changed([&](auto& d) { d["root"] = w.agent.roots.size(); }),
            "s.json: field 'root': must be in [0, " + std::to_string(w.agent.roots.size() - 1) +
                "], found " + std::to_string(w.agent.roots.size()));
  const std::string last_team = std::to_string(w.agent.teams.size() - 1);
  EXPECT_EQ(changed([](auto& d) { d["edges"][0]["team"] = -1; }),
            "s.json: field 'edges[0].team': must be in [0, " + last_team + "], found -1");
  EXPECT_EQ(changed([&](auto& d) { d["edges"][0]["team"] = w.agent.teams.size(); }),
            "s.json: field 'edges[0].team': must be in [0, " + last_team + "], found " +
                std::to_string(w.agent.teams.size()));
  EXPECT_TRUE(changed([](auto& d) {
                d["edges"][0]["edge"] = 1000;
              }).starts_with("s.json: field 'edges[0].edge': must be in [0, "));
  EXPECT_EQ(changed([](auto& d) { d["edges"][0]["wins"] = -3; }),
            "s.json: field 'edges[0].wins': expected a non-negative integer, got -3");
  EXPECT_EQ(changed([](auto& d) { d["edges"] = 5; }), "s.json: field 'edges': expected an array");
  EXPECT_EQ(error_of(nlohmann::json::array(), w.agent),
            "s.json: field '(document)': expected an object");
}

}  // namespace
}  // namespace tpgx::explain
