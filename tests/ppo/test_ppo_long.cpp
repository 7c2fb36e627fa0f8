// A short real training run on static50 improves the mean episode return.
#include <gtest/gtest.h>

#include "core/ppo/trainer.hpp"
#include "tests/ppo/ppo_testing.hpp"

namespace tpgx::ppo {
namespace {

TEST(PpoTrainingLong, MeanReturnImprovesOnStatic50) {
  PpoConfig c;
  c.n_steps = 256;  // 4096 samples per update, SB3's other defaults
  PpoTrainer t({c, testing::static50(), 1, 2});
  const UpdateReport first = t.run_update();
  UpdateReport last = first;
  for (int u = 1; u < 40; ++u) last = t.run_update();
  std::printf("mean return %.2f -> %.2f over %llu steps, goal rate %.2f -> %.2f\n",
              first.mean_return, last.mean_return, static_cast<unsigned long long>(last.steps),
              first.goal_rate, last.goal_rate);
  EXPECT_GT(last.mean_return, first.mean_return + 5);
}

}  // namespace
}  // namespace tpgx::ppo
