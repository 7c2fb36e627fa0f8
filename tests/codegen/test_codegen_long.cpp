// Long proofs of equality: the bundled agents over 100 traced episodes each (explain's traces:
// their observations in, their actions and paths to match), plain and pruned with the exact
// tier, and the pruned GEGELATI fixtures on every root; C compiled with the system's gcc (the
// fast tests, test_codegen, compile with clang as well).
#include <gtest/gtest.h>

#include "codegen/prepare.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "explain/trace.hpp"
#include "tests/codegen/codegen_testing.hpp"

namespace tpgx::codegen {
namespace {

namespace fs = std::filesystem;

using namespace codegen_test;

struct Traced {
  ObservationTable observations;
  std::vector<int> actions;
  std::vector<std::vector<int>> paths;  // vertex ids as the generated code writes them
};

Traced trace_100(const tpg::Agent& agent, const forest::ForestConfig& config) {
  Traced t;
  t.observations.width = static_cast<std::size_t>(agent.observation_size);
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  const std::string hash = tpg::agent_hash(agent);
  explain::EpisodeTrace trace;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    explain::trace_episode_into(trace, agent, compiled, hash, config, seed, 0);
    t.observations.values.insert(t.observations.values.end(), trace.observations.begin(),
                                 trace.observations.end());
    for (std::size_t i = 0; i < trace.steps.size(); ++i) {
      t.actions.push_back(trace.steps[i].action_id);
      std::vector<int> path;
      for (const explain::TeamVisit& v : trace.path(i)) path.push_back(static_cast<int>(v.team));
      path.push_back(static_cast<int>(agent.teams.size() + trace.steps[i].action_vertex));
      t.paths.push_back(std::move(path));
    }
  }
  return t;
}

CodegenOptions options_for(const PreparedAgent& p, const std::string& prefix) {
  CodegenOptions o;
  o.prefix = prefix;
  o.roots = p.roots;
  o.all_roots = true;
  o.path = true;
  o.agent_hash = tpg::agent_hash(p.agent);
  return o;
}

void check_bundled(const std::string& name) {
  const fs::path examples = fs::path(TPGX_SOURCE_DIR) / "examples";
  const tpg::Agent agent = tpg::load_agent(examples / "agents" / (name + ".json"));
  const forest::ForestConfig config =
      forest::load_forest_config(examples / "envs" / (name + ".json"));
  const Traced traced = trace_100(agent, config);
  ASSERT_GT(traced.actions.size(), 1000u) << name;
  std::vector<PreparedAgent> prepared;
  std::vector<GeneratedLibrary> libs;
  for (bool prune : {false, true}) {
    prepared.push_back(prepare_agent(agent, {0}, prune));
    libs.push_back(generate_c_library(prepared.back().agent,
                                      options_for(prepared.back(), name + (prune ? "_p" : ""))));
  }
  for (const std::string& cc : {host_compilers().front()}) {  // gcc (clang: the fast tests)
    const auto exe =
        build_driver({&libs[0], &libs[1]}, cc, build_folder(fs::path(cc).filename().string()));
    for (std::size_t lib = 0; lib < libs.size(); ++lib) {
      const bool prune = lib == 1;
      const std::string what = name + (prune ? " pruned, " : ", ") + cc;
      const auto runs = run_driver(exe, traced.observations, libs[lib], lib).at(0);
      ASSERT_EQ(runs.size(), traced.actions.size()) << what;
      std::size_t action_differences = 0, path_differences = 0;
      for (std::size_t i = 0; i < runs.size(); ++i) {
        action_differences += runs[i].action != traced.actions[i];
        if (!prune) path_differences += runs[i].path != traced.paths[i];
      }
      EXPECT_EQ(action_differences, 0u) << what << " against the traces";
      EXPECT_EQ(path_differences, 0u) << what << " against the traces";
      // Pruned paths are the pruned agent's: the engine on it gives them (and the programs run).
      expect_same_as_engine(runs, traced.observations, libs[lib], 0, agent, agent.roots[0],
                            prepared[lib].agent, what);
    }
  }
}

TEST(CodegenLong, Static50Over100TracedEpisodes) {
  TPGX_REQUIRE_HOST_COMPILERS();
  check_bundled("static50");
}
TEST(CodegenLong, Static100Over100TracedEpisodes) {
  TPGX_REQUIRE_HOST_COMPILERS();
  check_bundled("static100");
}
TEST(CodegenLong, DynamicOver100TracedEpisodes) {
  TPGX_REQUIRE_HOST_COMPILERS();
  check_bundled("dynamic");
}

// The pruned fixtures still make GEGELATI's decisions on every root.
TEST(CodegenLong, PrunedGegelatiFixturesEveryRoot) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  TPGX_REQUIRE_HOST_COMPILERS();
  const auto dir = tpgx::testing::gegelati_fixture_dir();
  const ObservationTable obs = read_observation_csv(dir / "observations.csv", 72);
  const std::vector<std::string> names = {"full", "best", "init"};
  std::vector<tpg::Agent> agents;
  std::vector<PreparedAgent> prepared;
  std::vector<GeneratedLibrary> libs;
  for (const std::string& name : names) {
    agents.push_back(tpg::import_gegelati_dot(dir / ("gegelati_" + name + ".dot")));
    std::vector<std::uint32_t> roots;
    for (std::uint32_t r = 0; r < agents.back().roots.size(); ++r) roots.push_back(r);
    prepared.push_back(prepare_agent(agents.back(), roots, true));
    libs.push_back(generate_c_library(prepared.back().agent, options_for(prepared.back(), name)));
  }
  for (const std::string& cc : {host_compilers().front()}) {  // gcc (clang: the fast tests)
    const auto exe = build_driver({&libs[0], &libs[1], &libs[2]}, cc,
                                  build_folder(fs::path(cc).filename().string()));
    for (std::size_t i = 0; i < names.size(); ++i) {
      const auto expected = tpgx::testing::read_csv_rows(dir / ("expected_" + names[i] + ".csv"));
      const auto by_root = run_driver(exe, obs, libs[i], i);
      std::size_t mismatches = 0;
      for (std::size_t k = 0; k < by_root.size(); ++k) {
        expect_same_as_engine(by_root[k], obs, libs[i], k, agents[i], agents[i].roots[k],
                              prepared[i].agent, names[i] + " pruned, " + cc);
        for (const auto& row : expected)
          if (std::stoul(row[0]) == k &&
              by_root[k].at(std::stoul(row[1])).action != std::stoi(row[2]))
            ++mismatches;
      }
      EXPECT_EQ(mismatches, 0u) << names[i] << " pruned, " << cc << " against GEGELATI";
    }
  }
}

}  // namespace
}  // namespace tpgx::codegen
