// Agent files: round trip, determinism of the text, and a clear error for every kind of damage.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/population.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::tpg {
namespace {

Agent sample_agent() {
  TrainParams p;
  p.nbRegisters = 16;
  p.nbProgramConstant = 5;
  p.tpg.nbRoots = 12;
  std::vector<std::string> labels;
  for (int i = 0; i < 40; ++i) labels.push_back(std::to_string(i).insert(0, "action "));
  Rng rng(42);
  Population pop = initial_population(p, labels, 72, rng);
  Agent a = pop.graph;
  a.roots = compute_roots(a);
  a.provenance = {{"note", "test"}};
  return a;
}

std::string agent_error_of(const nlohmann::json& doc) {
  try {
    agent_from_json(doc, "agent.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(AgentFile, RoundTripIsExactAndTextDeterministic) {
  const Agent a = sample_agent();
  const auto dir = std::filesystem::temp_directory_path() / "tpgx_agent_file_test";
  std::filesystem::create_directories(dir);
  save_agent(a, dir / "a.json");
  const Agent b = load_agent(dir / "a.json");
  EXPECT_TRUE(a.same_graph(b));
  EXPECT_EQ(a.provenance, b.provenance);
  EXPECT_EQ(agent_file_text(a), agent_file_text(b));
  EXPECT_EQ(agent_hash(a), agent_hash(b));
  std::filesystem::remove_all(dir);
}

// Every bundled agent loads and writes back to the same bytes (the loader reads every field the
// writer writes, and nothing else).
TEST(AgentFile, BundledAgentsRewriteByteForByte) {
  int agents = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(TPGX_SOURCE_DIR) / "examples" / "agents")) {
    const std::string text = read_file(entry.path());
    if (text.find("\"tpg-explain-agent\"") == std::string::npos) continue;  // PPO models
    SCOPED_TRACE(entry.path().string());
    EXPECT_EQ(agent_file_text(load_agent(entry.path())), text);
    ++agents;
  }
  EXPECT_GE(agents, 3);
}

TEST(AgentFile, DamageIsReportedNotCrashed) {
  const nlohmann::json good = agent_to_json(sample_agent());
  EXPECT_EQ(agent_error_of(good), "");
  auto with = [&](auto change) {
    nlohmann::json d = good;
    change(d);
    d.erase("content_hash");
    return agent_error_of(d);
  };
  EXPECT_NE(with([](auto& d) { d["version"] = 7; }).find("unsupported version 7"),
            std::string::npos);
  EXPECT_NE(with([](auto& d) {
              d["teams"][0]["edges"][0]["to"] = {{"team", 999}};
            }).find("team 999 does not exist"),
            std::string::npos);
  EXPECT_NE(with([](auto& d) {
              d["teams"][0]["edges"][0]["program"] = 5000;
            }).find("program 5000 does not exist"),
            std::string::npos);
  EXPECT_NE(with([](auto& d) {
              d["programs"][0]["lines"][0] = {1, 0, 2, 3};
            }).find("programs[0].lines[0]"),
            std::string::npos);
  EXPECT_NE(with([](auto& d) { d["observation_size"] = "72"; }).find("observation_size"),
            std::string::npos);
  EXPECT_NE(
      with([](auto& d) { d["programs"][0]["lines"][0][1] = 40; }).find("destination register 40"),
      std::string::npos);
  EXPECT_NE(with([](auto& d) {
              d["instruction_set"][0] = "teleport";
            }).find("unknown instruction 'teleport'"),
            std::string::npos);
  EXPECT_NE(with([](auto& d) { d["surprise"] = 1; }).find("'surprise': unknown key"),
            std::string::npos);
  // A cycle: team 0 -> team 1 -> team 0.
  EXPECT_NE(with([](auto& d) {
              d["teams"][0]["edges"][0]["to"] = {{"team", 1}};
              d["teams"][1]["edges"][0]["to"] = {{"team", 0}};
            }).find("cycle"),
            std::string::npos);
  // A tampered file with its hash kept.
  nlohmann::json tampered = good;
  tampered["programs"][0]["constants"][0] = 12345.0;
  EXPECT_NE(agent_error_of(tampered).find("content_hash"), std::string::npos);
  EXPECT_NE(agent_error_of(nlohmann::json::array()).find("not an agent file"), std::string::npos);
}

TEST(AgentFile, ExtractPolicyKeepsOnlyWhatTheRootReaches) {
  Agent a = sample_agent();
  a.teams[1].edges[0].destination = {VertexRef::kTeam, 2};
  a.roots = compute_roots(a);
  const Agent p = extract_policy(a, {VertexRef::kTeam, 1});
  EXPECT_EQ(p.teams.size(), 2u);
  EXPECT_EQ(p.roots.size(), 1u);
  EXPECT_NO_THROW(validate_agent(p));
  std::size_t edges = a.teams[1].edges.size() + a.teams[2].edges.size();
  std::size_t kept_edges = p.teams[0].edges.size() + p.teams[1].edges.size();
  EXPECT_EQ(edges, kept_edges);
}

}  // namespace
}  // namespace tpgx::tpg
