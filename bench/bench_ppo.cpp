// The PPO baseline (core/ppo): training environment steps per second (target >= 30,000 on 2
// cores, spec/ppo.md), and the per-decision cost of the policy network for docs/results.md's
// TPG-vs-PPO comparison (multiply-adds, nanoseconds, model size in bytes).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "core/forest/env.hpp"
#include "core/ppo/model.hpp"
#include "core/ppo/trainer.hpp"

namespace {

using namespace tpgx;

forest::ForestConfig static50() {
  return forest::load_forest_config(std::filesystem::path(TPGX_SOURCE_DIR) /
                                    "examples/envs/static50.json");
}

// One SB3-default update (2048 steps x 16 environments, 10 epochs of minibatches of 64) per
// iteration; steps/s is environment steps of training (rollout and gradient steps) per wall second.
void BM_PpoTrainingUpdate(benchmark::State& state) {
  ppo::PpoTrainer trainer({ppo::PpoConfig{}, static50(), 1, static_cast<int>(state.range(0))});
  trainer.run_update();  // warm-up: first episodes, allocations
  double rollout = 0, train = 0;
  for (auto _ : state) {
    const ppo::UpdateReport r = trainer.run_update();
    rollout += r.rollout_seconds;
    train += r.train_seconds;
  }
  const double steps = static_cast<double>(state.iterations()) * ppo::PpoConfig{}.rollout_size();
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["rollout_share"] = rollout / (rollout + train);
  state.counters["threads"] = trainer.threads();
}
BENCHMARK(BM_PpoTrainingUpdate)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// One greedy decision of the study's policy network (72-64-64-40): forward pass and argmax, on
// observations of a real episode.
void BM_PpoDecision(benchmark::State& state) {
  const forest::ForestConfig env_config = static50();
  const ppo::PpoModel model(ppo::PpoConfig{}, env_config, 1);
  std::vector<std::vector<double>> observations;
  forest::ForestEnv env(env_config);
  env.reset(0);
  for (int i = 0; i < 256 && !env.done(); ++i) {
    observations.emplace_back(env.observation(), env.observation() + env_config.n_lidar_beams);
    env.step(i % 3 == 0 ? 9 : 5);
  }
  const train::Policy policy = ppo::greedy_policy(model)();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(policy(observations[i].data()));
    if (++i == observations.size()) i = 0;
  }
  state.counters["decisions_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["multiply_adds"] = static_cast<double>(model.policy.multiply_adds());
  state.counters["policy_parameters"] = static_cast<double>(model.policy.parameter_count());
  state.counters["policy_bytes_float32"] =
      static_cast<double>(model.policy.parameter_count() * sizeof(float));
  state.counters["model_file_bytes"] =
      static_cast<double>(ppo::model_to_json(model).dump(1).size() + 1);
}
BENCHMARK(BM_PpoDecision)->Unit(benchmark::kNanosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
