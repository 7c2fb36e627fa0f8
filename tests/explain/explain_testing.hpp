#pragma once
// Shared by the explain tests: agents to explain (code-built random agents, which need no file,
// and the GEGELATI fixtures when present), the untraced reference loop, and temporary folders.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/forest/config.hpp"
#include "core/forest/env.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "testkit/synthetic_agent.hpp"
#include "tests/common/fixtures.hpp"

// The explain tests use the testkit's agents as their own.
namespace tpgx::explain {
using testkit::make_cautious_agent;
using testkit::make_random_agent;
using testkit::RandomAgentOptions;
}  // namespace tpgx::explain

namespace tpgx::explain::explain_test {

inline forest::ForestConfig study_forest() { return forest::ForestConfig{}; }

// Random agents of a few shapes (deeper graphs and larger read sets for larger `seed`s).
inline tpg::Agent random_agent(std::uint64_t seed) {
  RandomAgentOptions o;
  o.teams = 3 + static_cast<int>(seed % 6);
  o.max_lines = 4 + static_cast<int>(seed % 9);
  return make_random_agent(seed, o);
}

// The agents and environments bundled in examples/ (agents/NAME, envs/NAME).
inline tpg::Agent bundled(const char* name) {
  return tpg::load_agent(std::filesystem::path(TPGX_SOURCE_DIR) / "examples" / "agents" / name);
}
inline forest::ForestConfig bundled_env(const char* name) {
  return forest::load_forest_config(std::filesystem::path(TPGX_SOURCE_DIR) / "examples" / "envs" /
                                    name);
}

// Equal to the bit: NaN equals NaN, -0 differs from +0.
inline bool same_bits(double a, double b) {
  return std::isnan(a) ? std::isnan(b) : a == b && std::signbit(a) == std::signbit(b);
}

inline tpg::Agent fixture_agent(const char* name) {
  return tpg::import_gegelati_dot(tpgx::testing::gegelati_fixture_dir() / name);
}

// What the untraced engine does: the plain decide() overload, no observer, no recorder.
struct UntracedEpisode {
  std::vector<int> actions;
  std::vector<std::uint32_t> path_lengths;
  forest::Outcome outcome = forest::Outcome::Running;
};
inline UntracedEpisode play_untraced(const tpg::Agent& agent, const forest::ForestConfig& config,
                                     std::uint64_t seed, tpg::VertexRef root) {
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  tpg::DecisionState state(compiled);
  forest::ForestEnv env(config);
  env.reset(seed);
  UntracedEpisode e;
  while (!env.done()) {
    const tpg::Decision d = tpg::decide(compiled, state, root, env.observation());
    e.actions.push_back(d.action_id);
    e.path_lengths.push_back(d.path_length);
    env.step(d.action_id);
  }
  e.outcome = env.outcome();
  return e;
}

// A fresh folder for one test, removed by the destructor.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("tpgx_explain_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace tpgx::explain::explain_test
