// Writing the HTML report of a 1200-step episode (webview/, docs/report.md; targets: <= 3 s and
// <= 10 MB). The cautious synthetic agent creeps along until truncation, so the episode is as
// long as the study's forests allow; the page's time to interactive is measured by the browser
// test (tests/webview).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "core/forest/config.hpp"
#include "explain/synthetic_agent.hpp"
#include "explain/trace.hpp"
#include "webview/report.hpp"

namespace {

using namespace tpgx;

// The first seed whose cautious episode runs to max_steps.
std::uint64_t full_length_seed(const tpg::Agent& agent, const forest::ForestConfig& config) {
  for (std::uint64_t seed = 0; seed < 100; ++seed)
    if (explain::trace_episode(agent, config, seed).steps.size() ==
        static_cast<std::size_t>(config.max_steps))
      return seed;
  throw std::runtime_error("no seed in 0..99 gives a full-length cautious episode");
}

void write_report_1200_steps(benchmark::State& state) {
  const tpg::Agent agent = explain::make_cautious_agent();
  const forest::ForestConfig config = forest::load_forest_config(
      std::filesystem::path(TPGX_SOURCE_DIR) / "examples/envs/static50.json");
  webview::ReportOptions options;
  options.seed = full_length_seed(agent, config);
  const auto dir =
      std::filesystem::temp_directory_path() / ("tpgx-bench-webview-" + std::to_string(::getpid()));
  webview::ReportFiles report;
  for (auto _ : state) report = webview::write_report(agent, config, options, dir);
  std::filesystem::remove_all(dir);
  state.counters["steps"] = static_cast<double>(report.steps);
  state.counters["explained_steps"] = static_cast<double>(report.explained_steps);
  state.counters["MB"] = static_cast<double>(report.bytes()) / 1e6;
}
BENCHMARK(write_report_1200_steps)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
