// Simulator speed on the study's three configurations (docs/forest.md, targets: >= 1e6 steps/s
// on static50, >= 6e5 on static100 and dynamic, one thread).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "core/forest/config.hpp"
#include "core/forest/forest.hpp"
#include "core/forest/lidar.hpp"
#include "core/forest/random_rollout.hpp"

namespace {

using namespace tpgx::forest;

ForestConfig example(const char* name) {
  return load_forest_config(std::filesystem::path(TPGX_SOURCE_DIR) / "examples" / "envs" / name);
}

// The workload of `tpg-explain bench sim`: random actions, a reset at each episode end.
void random_steps(benchmark::State& state, const char* env) {
  RandomRollout rollout(example(env), 0);
  constexpr std::uint64_t kBatch = 1024;
  for (auto _ : state) rollout.run(kBatch);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kBatch));
  state.counters["episode_steps"] =
      static_cast<double>(rollout.steps()) / static_cast<double>(rollout.episodes() + 1);
}

void reset_forest(benchmark::State& state, const char* env) {
  const ForestConfig config = example(env);
  std::vector<Tree> trees;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    generate_forest_into(config, seed++, trees);
    benchmark::DoNotOptimize(trees.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// One scan from positions spread over the area.
void lidar_scan(benchmark::State& state, const char* env) {
  const ForestConfig config = example(env);
  const auto trees = generate_forest(config, 1);
  const Lidar lidar(config);
  std::vector<double> out(config.n_lidar_beams);
  tpgx::Rng rng(3);
  std::vector<std::pair<double, double>> positions(4096);
  for (auto& p : positions) p = {rng.uniform(-10, 10), rng.uniform(-2, 24)};
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& [x, y] = positions[k++ % positions.size()];
    lidar.scan(trees, x, y, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_CAPTURE(random_steps, static50, "static50.json");
BENCHMARK_CAPTURE(random_steps, static100, "static100.json");
BENCHMARK_CAPTURE(random_steps, dynamic, "dynamic.json");
BENCHMARK_CAPTURE(reset_forest, static50, "static50.json");
BENCHMARK_CAPTURE(reset_forest, static100, "static100.json");
BENCHMARK_CAPTURE(reset_forest, dynamic, "dynamic.json");
BENCHMARK_CAPTURE(lidar_scan, static50, "static50.json");
BENCHMARK_CAPTURE(lidar_scan, static100, "static100.json");
BENCHMARK_CAPTURE(lidar_scan, dynamic, "dynamic.json");

}  // namespace

BENCHMARK_MAIN();
