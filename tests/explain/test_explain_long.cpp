// Long checks: tracing never changes a decision over many agents, roots and forests, and beams
// outside the read sets never change one, over whole episodes.
#include <gtest/gtest.h>

#include "core/util/rng.hpp"
#include "explain/trace.hpp"
#include "tests/explain/explain_testing.hpp"

namespace tpgx::explain {
namespace {

using explain_test::play_untraced;
using explain_test::study_forest;

void expect_identical(const tpg::Agent& agent, const forest::ForestConfig& config,
                      std::uint64_t seed, std::uint32_t root) {
  const EpisodeTrace t = trace_episode(agent, config, seed, root);
  const auto u = play_untraced(agent, config, seed, agent.roots[root]);
  ASSERT_EQ(t.steps.size(), u.actions.size()) << "seed " << seed << " root " << root;
  for (std::size_t i = 0; i < u.actions.size(); ++i) {
    ASSERT_EQ(t.steps[i].action_id, u.actions[i])
        << "seed " << seed << " root " << root << " step " << i;
    ASSERT_EQ(t.steps[i].visit_count + 1, u.path_lengths[i]);
  }
  ASSERT_EQ(t.outcome, u.outcome);
}

TEST(ExplainLong, TracingNeverChangesADecision) {
  forest::ForestConfig dense = study_forest();
  dense.n_trees = 100;
  forest::ForestConfig moving = study_forest();
  moving.y_static_limit = 10;
  for (std::uint64_t a = 0; a < 30; ++a) {
    RandomAgentOptions o;
    o.teams = 2 + static_cast<int>(a % 10);
    o.max_edges = 2 + static_cast<int>(a % 4);
    o.max_lines = 3 + static_cast<int>(a % 12);
    const tpg::Agent agent = make_random_agent(1000 + a, o);
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      const forest::ForestConfig& config = seed % 3 == 0   ? study_forest()
                                           : seed % 3 == 1 ? dense
                                                           : moving;
      for (std::uint32_t root = 0; root < agent.roots.size(); ++root)
        expect_identical(agent, config, seed, root);
    }
  }
}

TEST(ExplainLong, TracingNeverChangesAGegelatiDecision) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const tpg::Agent full = explain_test::fixture_agent("gegelati_full.dot");
  for (std::uint32_t root = 0; root < full.roots.size(); ++root)
    for (std::uint64_t seed = 0; seed < 10; ++seed)
      expect_identical(full, study_forest(), seed, root);
}

TEST(ExplainLong, UnreadBeamsNeverMatterOverWholeEpisodes) {
  for (std::uint64_t a = 0; a < 20; ++a) {
    const tpg::Agent agent = explain_test::random_agent(a + 100);
    const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
    tpg::DecisionState state(compiled);
    const EpisodeTrace t = trace_episode(agent, study_forest(), a, 0);
    Rng rng(a);
    for (std::size_t i = 0; i < t.steps.size(); ++i) {
      std::vector<char> is_read(t.observation_size, 0);
      for (auto b : t.read_beams(i)) is_read[b] = 1;
      std::vector<double> x(t.observation(i).begin(), t.observation(i).end());
      for (std::size_t b = 0; b < x.size(); ++b)
        if (!is_read[b]) x[b] = rng.uniform01();
      ASSERT_EQ(tpg::decide(compiled, state, t.root_vertex, x.data()).action_id,
                t.steps[i].action_id)
          << "agent " << a << " step " << i;
    }
  }
}

}  // namespace
}  // namespace tpgx::explain
