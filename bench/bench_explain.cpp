// The explain layer's speed (docs/explain.md; targets: a traced episode costs at most 2x an
// untraced one, a 1200-step trace and `why` for one step well under a second each, stats over
// 100 episodes in a few seconds). Run with --benchmark_repetitions=5 to read medians.
#include <benchmark/benchmark.h>

#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>

#include "core/forest/config.hpp"
#include "core/forest/env.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/util/json_config.hpp"
#include "core/util/memory_policy.hpp"
#include "explain/attribution.hpp"
#include "explain/episode.hpp"
#include "explain/stats.hpp"
#include "explain/trace.hpp"
#include "explain/trace_compare.hpp"
#include "explain/trace_json.hpp"
#include "testkit/synthetic_agent.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tpgx;
using namespace tpgx::explain;
using tpgx::testkit::make_cautious_agent;

forest::ForestConfig study_forest() {
  return forest::load_forest_config(fs::path(TPGX_SOURCE_DIR) / "examples" / "envs" /
                                    "static50.json");
}

// The agents to measure: a bundled trained agent when there is one, the GEGELATI fixture's best
// policy when present, and the code-built cautious agent always.
struct Subject {
  std::string name;
  tpg::Agent agent;
};
std::vector<Subject> subjects() {
  std::vector<Subject> out;
  const fs::path bundled = fs::path(TPGX_SOURCE_DIR) / "examples" / "agents";
  if (fs::is_directory(bundled)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(bundled))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      try {
        out.push_back({"bundled:" + file.filename().string(), tpg::load_agent(file)});
        break;
      } catch (const ConfigError&) {
        // Not a TPG agent (a PPO model shares the folder).
      }
    }
  }
  const fs::path fixture = fs::path(TPGX_DEFAULT_FIXTURES) / "gegelati_best.dot";
  if (fs::exists(fixture)) out.push_back({"gegelati_best", tpg::import_gegelati_dot(fixture)});
  out.push_back({"cautious", make_cautious_agent()});
  return out;
}

// The first seed whose episode runs the full max_steps (else the longest of the first 300).
std::uint64_t longest_seed(const tpg::Agent& agent, const forest::ForestConfig& config) {
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  tpg::DecisionState state(compiled);
  forest::ForestEnv env(config);
  NullRecorder none;
  std::uint64_t best = 0;
  int best_steps = -1;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    play_episode(compiled, state, env, seed, agent.roots[0], none);
    if (env.steps() > best_steps) {
      best_steps = env.steps();
      best = seed;
    }
    if (best_steps >= config.max_steps) break;
  }
  return best;
}

struct Fixture {
  tpg::Agent agent;
  tpg::CompiledAgent compiled;
  std::string hash;
  forest::ForestConfig config;
  std::uint64_t seed;
};
Fixture make_fixture(const Subject& s) {
  Fixture f{s.agent, tpg::compile_agent(s.agent), tpg::agent_hash(s.agent), study_forest(), 0};
  f.seed = longest_seed(f.agent, f.config);
  return f;
}

void episode_untraced(benchmark::State& state, const Fixture& f) {
  tpg::DecisionState decisions(f.compiled);
  forest::ForestEnv env(f.config);
  NullRecorder none;
  for (auto _ : state) {
    play_episode(f.compiled, decisions, env, f.seed, f.agent.roots[0], none);
    benchmark::DoNotOptimize(env.y());
  }
  state.counters["steps"] = env.steps();
}

void episode_traced(benchmark::State& state, const Fixture& f) {
  std::size_t steps = 0;
  for (auto _ : state) {
    const EpisodeTrace t = trace_episode(f.agent, f.compiled, f.hash, f.config, f.seed, 0);
    steps = t.steps.size();
    benchmark::DoNotOptimize(t.steps.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
}

// The same with one EpisodeTrace reused, as a caller tracing many episodes does: no allocation
// (and no fresh memory pages) once warm, so it measures the recording itself.
void episode_traced_reused(benchmark::State& state, const Fixture& f) {
  EpisodeTrace t;
  for (auto _ : state) {
    trace_episode_into(t, f.agent, f.compiled, f.hash, f.config, f.seed, 0);
    benchmark::DoNotOptimize(t.steps.data());
  }
  state.counters["steps"] = static_cast<double>(t.steps.size());
}

// What `tpg-explain trace` does after loading: trace, then the file text.
void trace_to_text(benchmark::State& state, const Fixture& f) {
  std::size_t bytes = 0;
  for (auto _ : state) {
    const EpisodeTrace t = trace_episode(f.agent, f.compiled, f.hash, f.config, f.seed, 0);
    bytes = trace_file_text(t).size();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

// What `trace --verify` does after reading the file: parse, replay, compare.
void trace_verify(benchmark::State& state, const Fixture& f) {
  const std::string text =
      trace_file_text(trace_episode(f.agent, f.compiled, f.hash, f.config, f.seed, 0));
  for (auto _ : state) {
    const EpisodeTrace recorded = trace_from_json(parse_json_text(text, "bench"), "bench");
    const EpisodeTrace replayed = trace_episode(f.agent, f.compiled, f.hash, f.config, f.seed, 0);
    benchmark::DoNotOptimize(first_difference(recorded, replayed).has_value());
  }
}

// `why` for the episode's most fragile step: fragile steps, attribution, thresholds.
void why_step(benchmark::State& state, const Fixture& f) {
  const EpisodeTrace t = trace_episode(f.agent, f.compiled, f.hash, f.config, f.seed, 0);
  const auto fragile = fragile_steps(t, 10);
  const std::size_t step = fragile.empty() ? 0 : fragile.front().step;
  std::size_t read = 0;
  for (auto _ : state) {
    const auto list = fragile_steps(t, 10);
    const StepExplanation e = explain_step(&f.agent, t, step);
    read = e.read_beams.size();
    benchmark::DoNotOptimize(why_to_json(&f.agent, t, e, list, {}).size());
  }
  state.counters["read_beams"] = static_cast<double>(read);
}

void stats_100(benchmark::State& state, const Fixture& f) {
  std::uint64_t decisions = 0;
  for (auto _ : state) decisions = collect_stats(f.agent, f.config, {0, 99}, 0).decisions;
  state.counters["decisions"] = static_cast<double>(decisions);
}

void register_all() {
  static std::vector<Fixture> fixtures;  // referenced by the registered benchmarks
  const auto list = subjects();
  fixtures.reserve(list.size());
  for (const Subject& s : list) {
    const Fixture& f = fixtures.emplace_back(make_fixture(s));
    const std::string n = s.name;
    benchmark::RegisterBenchmark(("episode_untraced/" + n).c_str(), episode_untraced, f)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("episode_traced/" + n).c_str(), episode_traced, f)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("episode_traced_reused/" + n).c_str(), episode_traced_reused, f)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("trace_to_text/" + n).c_str(), trace_to_text, f)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("trace_verify/" + n).c_str(), trace_verify, f)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("why_step/" + n).c_str(), why_step, f)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("stats_100_episodes/" + n).c_str(), stats_100, f)
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

// What one fresh 4 KiB page costs on this machine (first touch of new anonymous memory): the
// price a trace pays for every page it fills when its memory comes fresh from the kernel.
void fresh_page_touch(benchmark::State& state) {
  constexpr std::size_t kPages = 2048, kPage = 4096;
  double touching = 0;  // seconds spent touching, mmap and munmap left out
  for (auto _ : state) {
    void* block =
        ::mmap(nullptr, kPages * kPage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (block == MAP_FAILED) {
      state.SkipWithError("mmap failed");
      return;
    }
    auto* bytes = static_cast<volatile char*>(block);
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t p = 0; p < kPages; ++p) bytes[p * kPage] = 1;
    touching += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ::munmap(block, kPages * kPage);
  }
  state.counters["us_per_page"] = 1e6 * touching / static_cast<double>(state.iterations() * kPages);
}

int main(int argc, char** argv) {
  // As the CLI does (core/util/memory_policy.hpp): freed traces are reused, not re-faulted.
  tpgx::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  benchmark::RegisterBenchmark("fresh_page_touch", fresh_page_touch)->Unit(benchmark::kMillisecond);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
