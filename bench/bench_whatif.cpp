// Explanations that reach the outcome (docs/explain.md; targets: whatif over a whole episode of
// the bundled static50 agent, its longest of seeds 0..299, in <= 30 s on 2 threads; over the
// bundled dynamic agent's longest collision episode of seeds 0..99 in <= 10 s; the certified
// radius of one decision in <= 5 ms). Run with --benchmark_repetitions=3 to read medians.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "core/forest/config.hpp"
#include "core/forest/env.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "explain/episode.hpp"
#include "explain/robustness.hpp"
#include "explain/trace.hpp"
#include "explain/whatif.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tpgx;
using namespace tpgx::explain;

const fs::path kExamples = fs::path(TPGX_SOURCE_DIR) / "examples";

struct Subject {
  std::string name;
  tpg::Agent agent;
  forest::ForestConfig config;
  EpisodeTrace trace;
};

// The longest episode among `seeds` (ending in a collision when `collision`; ties: first seed).
Subject subject(const std::string& name, std::uint64_t seeds, bool collision) {
  Subject s{name,
            tpg::load_agent(kExamples / "agents" / (name + ".json")),
            forest::load_forest_config(kExamples / "envs" / (name + ".json")),
            {}};
  const tpg::CompiledAgent compiled = tpg::compile_agent(s.agent);
  tpg::DecisionState state(compiled);
  forest::ForestEnv env(s.config);
  NullRecorder none;
  std::uint64_t best = 0;
  int best_steps = -1;
  for (std::uint64_t seed = 0; seed < seeds; ++seed) {
    play_episode(compiled, state, env, seed, s.agent.roots[0], none);
    if (collision && env.outcome() != forest::Outcome::Collision) continue;
    if (env.steps() > best_steps) {
      best_steps = env.steps();
      best = seed;
    }
  }
  s.trace = trace_episode(s.agent, s.config, best, 0);
  return s;
}

void whatif_episode(benchmark::State& state, const Subject& s, bool shortcuts) {
  WhatifOptions o;
  o.threads = static_cast<int>(state.range(0));
  o.shortcuts = shortcuts;
  WhatifResult r;
  for (auto _ : state) {
    r = whatif(s.agent, s.trace, o);
    benchmark::DoNotOptimize(r.steps.data());
  }
  state.counters["seed"] = static_cast<double>(s.trace.seed);
  state.counters["steps"] = static_cast<double>(s.trace.steps.size());
  state.counters["simulated_steps"] = static_cast<double>(r.counts.simulated_steps);
  state.counters["rollouts"] = static_cast<double>(r.counts.rollouts);
}

// One decision's certified radius, cycling over the steps of the episode; the time per iteration
// is the mean cost of one decision.
void certify_decision(benchmark::State& state, const Subject& s) {
  DecisionCertifier certifier(s.agent, s.trace);
  std::size_t k = 0, evaluations = 0, n = 0;
  for (auto _ : state) {
    const CertifiedRadius c = certifier.certify(k);
    evaluations += c.evaluations;
    ++n;
    benchmark::DoNotOptimize(c.radius);
    k = (k + 1) % s.trace.steps.size();
  }
  state.counters["evaluations"] = static_cast<double>(evaluations) / static_cast<double>(n);
}

// The slowest decision of the episode, certified again and again.
void certify_slowest_decision(benchmark::State& state, const Subject& s) {
  DecisionCertifier certifier(s.agent, s.trace);
  std::size_t slowest = 0, most = 0;
  for (std::size_t k = 0; k < s.trace.steps.size(); ++k) {
    std::size_t work = 0;
    for (const ProgramRun& run : s.trace.programs(k)) work += run.effective_lines;
    if (work > most) {
      most = work;
      slowest = k;
    }
  }
  for (auto _ : state) benchmark::DoNotOptimize(certifier.certify(slowest).radius);
  state.counters["step"] = static_cast<double>(slowest);
  state.counters["effective_lines"] = static_cast<double>(most);
}

void register_all() {
  static const Subject static50 = subject("static50", 300, false);
  static const Subject dynamic = subject("dynamic", 100, true);
  for (int threads : {1, 2}) {
    benchmark::RegisterBenchmark("whatif_episode/static50_longest", whatif_episode, static50, true)
        ->Arg(threads)
        ->Unit(benchmark::kSecond)
        ->Iterations(1)
        ->UseRealTime();
    benchmark::RegisterBenchmark("whatif_episode/dynamic_longest_collision", whatif_episode,
                                 dynamic, true)
        ->Arg(threads)
        ->Unit(benchmark::kSecond)
        ->Iterations(1)
        ->UseRealTime();
  }
  // The plain computation (no shortcut), for the speed-up the shortcuts give.
  benchmark::RegisterBenchmark("whatif_episode_plain/dynamic_longest_collision", whatif_episode,
                               dynamic, false)
      ->Arg(2)
      ->Unit(benchmark::kSecond)
      ->Iterations(1)
      ->UseRealTime();
  for (const Subject* s : {&static50, &dynamic}) {
    benchmark::RegisterBenchmark(("certify_decision/" + s->name).c_str(), certify_decision, *s)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("certify_slowest_decision/" + s->name).c_str(),
                                 certify_slowest_decision, *s)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
