// `tpg-explain bench`: speed measurements. This file owns the parent command and `bench sim`;
// other families add their own `bench X` through app.get_subcommand("bench").
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "core/forest/config.hpp"
#include "core/forest/random_rollout.hpp"

namespace tpgx::cli {
namespace {

struct BenchSimOptions {
  std::string env;
  double seconds = 2;
  std::uint64_t seed = 0;
};

// Steps in chunks so that reading the clock costs nothing measurable.
constexpr std::uint64_t kChunk = 16384;

int run_bench_sim(const BenchSimOptions& o) {
  const forest::ForestConfig config = forest::load_forest_config(o.env);
  forest::RandomRollout rollout(config, o.seed);
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  double elapsed = 0;
  do {
    rollout.run(kChunk);
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < o.seconds);
  std::cout << "env: " << o.env << "\n"
            << "seconds: " << elapsed << "\n"
            << "steps: " << rollout.steps() << "\n"
            << "episodes: " << rollout.episodes() << "\n"
            << "steps_per_second: " << std::llround(rollout.steps() / elapsed) << "\n";
  return kOk;
}

}  // namespace

void register_bench_commands(CLI::App& app, Registry& registry) {
  CLI::App* bench = app.add_subcommand("bench", "Measure the speed of the simulator and agents");
  bench->require_subcommand(1);

  auto o = std::make_shared<BenchSimOptions>();
  CLI::App* sim = registry.add(
      *bench, "sim",
      "Simulator steps per second with uniformly random actions, a new forest seed per episode",
      [o] { return run_bench_sim(*o); });
  sim->add_option("--env", o->env, "Env config file (JSON, docs/env-config-format.md)")->required();
  sim->add_option("--seconds", o->seconds, "How long to run (default 2)")
      ->check(CLI::Range(0.001, 3600.0));
  sim->add_option("--seed", o->seed, "First forest seed and action stream (default 0)")
      ->check(integer_in(0));
}

}  // namespace tpgx::cli
