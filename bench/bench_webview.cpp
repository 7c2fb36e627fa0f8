// Writing the HTML report (webview/, docs/report.md; targets: a 1200-step episode of any bundled
// agent in <= 3 s and <= 5 MB). For each bundled agent (examples/agents/{static50,static100,
// dynamic}.json on its own forest) the episode is the longest among seeds 0..99 (ties: the lower
// seed); the cautious synthetic agent creeps to the 1200-step truncation. The page's time to
// interactive is measured by the browser test (tests/webview).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "testkit/synthetic_agent.hpp"
#include "explain/trace.hpp"
#include "webview/report.hpp"

namespace {

using namespace tpgx;
namespace fs = std::filesystem;

// The seed of 0..99 with the longest episode.
std::uint64_t longest_seed(const tpg::Agent& agent, const forest::ForestConfig& config) {
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  const std::string hash = tpg::agent_hash(agent);
  explain::EpisodeTrace trace;
  std::uint64_t best = 0;
  std::size_t longest = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    explain::trace_episode_into(trace, agent, compiled, hash, config, seed, 0);
    if (trace.steps.size() > longest) {
      longest = trace.steps.size();
      best = seed;
    }
  }
  return best;
}

void write_report(benchmark::State& state, const tpg::Agent& agent,
                  const forest::ForestConfig& config, std::uint64_t seed) {
  webview::ReportOptions options;
  options.seed = seed;
  const fs::path dir =
      fs::temp_directory_path() / ("tpgx-bench-webview-" + std::to_string(::getpid()));
  webview::ReportFiles report;
  for (auto _ : state) report = webview::write_report(agent, config, options, dir);
  fs::remove_all(dir);
  state.counters["seed"] = static_cast<double>(seed);
  state.counters["steps"] = static_cast<double>(report.steps);
  state.counters["explained_steps"] = static_cast<double>(report.explained_steps);
  state.counters["MB"] = static_cast<double>(report.bytes()) / 1e6;
}

void register_bundled(const std::string& name) {
  const fs::path root(TPGX_SOURCE_DIR);
  const tpg::Agent agent = tpg::load_agent(root / "examples/agents" / (name + ".json"));
  const forest::ForestConfig config =
      forest::load_forest_config(root / "examples/envs" / (name + ".json"));
  const std::uint64_t seed = longest_seed(agent, config);
  benchmark::RegisterBenchmark(
      ("write_report/" + name).c_str(),
      [agent, config, seed](benchmark::State& state) { write_report(state, agent, config, seed); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->MinTime(2.0);
}

void register_cautious() {
  const tpg::Agent agent = testkit::make_cautious_agent();
  const forest::ForestConfig config =
      forest::load_forest_config(fs::path(TPGX_SOURCE_DIR) / "examples/envs/static50.json");
  const std::uint64_t seed = longest_seed(agent, config);
  benchmark::RegisterBenchmark(
      "write_report/cautious",
      [agent, config, seed](benchmark::State& state) { write_report(state, agent, config, seed); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->MinTime(2.0);
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* name : {"static50", "static100", "dynamic"}) register_bundled(name);
  register_cautious();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
