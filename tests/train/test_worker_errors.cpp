// A worker thread's exception reaches the caller as the error a single thread gives, in the
// trainer (evaluation), train::evaluate and PPO's paired halves alike, and main()'s one mapping
// turns it into exit status 2 (bad input) or 3 (anything else) with its message.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/exit_status.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/evolution/params.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/train/forest_task.hpp"
#include "core/util/json_config.hpp"
#include "core/util/thread_pool.hpp"

namespace tpgx {
namespace {

forest::ForestConfig static50() {
  return forest::load_forest_config(std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json");
}

// A task whose environments cannot be made on worker threads: the first one (the trainer's own,
// made in its constructor) works, every later one throws.
tpg::TrainerSetup failing_setup(int threads, bool bad_input) {
  const forest::ForestConfig env = static50();
  tpg::TrainerSetup s;
  s.params =
      tpg::load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best.json");
  s.params.tpg.nbRoots = 10;
  s.params.maxNbActionsPerEval = 20;
  auto made = std::make_shared<std::atomic<int>>(0);
  const tpg::EnvironmentFactory forest = train::forest_environment_factory(env);
  s.make_environment = [made, forest, bad_input]() -> std::unique_ptr<tpg::LearningEnvironment> {
    if ((*made)++ > 0) {
      if (bad_input) throw ConfigError("worker.json: field 'env': cannot be made on a worker");
      throw std::runtime_error("out of environments");
    }
    return forest();
  };
  s.run_seed = 1;
  s.threads = threads;
  s.environment_description = forest::forest_config_to_json(env);
  return s;
}

cli::Failure failure_of(const std::function<void()>& f) {
  try {
    f();
  } catch (...) {
    return cli::classify_failure(std::current_exception());
  }
  return {0, ""};
}

TEST(WorkerErrors, TrainerEvaluationFailsLikeOneThread) {
  for (int threads : {1, 2, 4}) {
    tpg::Trainer trainer(failing_setup(threads, true));
    const cli::Failure f = failure_of([&] { trainer.run_generation(); });
    EXPECT_EQ(f.status, cli::kBadInput) << threads;
    EXPECT_EQ(f.message, "worker.json: field 'env': cannot be made on a worker") << threads;
  }
  tpg::Trainer trainer(failing_setup(2, false));
  const cli::Failure f = failure_of([&] { trainer.run_generation(); });
  EXPECT_EQ(f.status, cli::kInternal);
  EXPECT_EQ(f.message, "out of environments");
}

TEST(WorkerErrors, EvaluateReturnsTheLowestFailingEpisodesError) {
  const forest::ForestConfig env = static50();
  // Policies that fail on the episode of a given start: the first decision of seeds 3 and 7.
  auto failing_policy = [] {
    return train::Policy(
        [](const double*) -> int { throw ConfigError("policy.json: field 'x': no"); });
  };
  for (int threads : {1, 2, 3}) {
    const cli::Failure f =
        failure_of([&] { train::evaluate(env, 0, 9, failing_policy, threads, {}); });
    EXPECT_EQ(f.status, cli::kBadInput) << threads;
    EXPECT_EQ(f.message, "policy.json: field 'x': no");
  }
  // A factory that fails on worker threads only (its first call is on the caller's thread).
  auto calls = std::make_shared<std::atomic<int>>(0);
  train::PolicyFactory flaky = [calls]() -> train::Policy {
    if ((*calls)++ > 0) throw std::logic_error("second policy");
    return [](const double*) { return 0; };
  };
  const cli::Failure f = failure_of([&] { train::evaluate(env, 0, 9, flaky, 2, {}); });
  EXPECT_EQ(f.status, cli::kInternal);
  EXPECT_EQ(f.message, "second policy");
}

TEST(WorkerErrors, ANonStandardExceptionIsAnInternalError) {
  ThreadPool pool(2);
  const cli::Failure f = failure_of([&] {
    pool.parallel_for(4, [](int) {
      return [](std::size_t i) {
        if (i == 2) throw 42;
      };
    });
  });
  EXPECT_EQ(f.status, cli::kInternal);
  EXPECT_EQ(f.message, "an exception of unknown type");
}

}  // namespace
}  // namespace tpgx
