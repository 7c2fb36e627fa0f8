// Picture speed (docs/render.md; targets: one trajectory image of a 1200-step episode well under a
// second, 1200 frames under a minute, the bundled agents' graphs to SVG under 2 s each, a 400-team
// graph in a few seconds). Run with --benchmark_repetitions to read medians.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/forest/config.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "render/graph_dot.hpp"
#include "render/png_writer.hpp"
#include "render/trajectory_image.hpp"
#include "testkit/render_agents.hpp"

namespace {

using namespace tpgx;
using namespace tpgx::render;

forest::ForestConfig dynamic_config() {
  return forest::load_forest_config(std::filesystem::path(TPGX_SOURCE_DIR) / "examples" / "envs" /
                                    "dynamic.json");
}

// A LiDAR-guided wander that lasts the whole 1200 steps (truncation): keep a heading while its
// beam sees 1.5 m free, else take the freest heading that keeps away from the goal and the edges.
// Seeds are tried until one lasts; every action also gets a three-beam read set.
TrajectoryInput long_episode() {
  const forest::ForestConfig c = dynamic_config();
  constexpr int kBeam[4] = {18, 36, 54, 0};    // forward, left, backward, right
  constexpr int kAction[4] = {4, 14, 24, 34};  // each at 0.5 m/s
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    forest::ForestEnv env(c);
    env.reset(seed);
    std::vector<int> actions;
    std::vector<std::vector<std::uint16_t>> reads;
    int heading = 1;
    while (!env.done()) {
      const auto free = [&](int h) {
        const bool blocked = (h == 0 && env.y() > 8) || (h == 2 && env.y() < 0) ||
                             (h == 1 && env.x() < -8) || (h == 3 && env.x() > 8);
        return blocked ? 0.0 : env.lidar_distances()[kBeam[h]];
      };
      if (free(heading) < 1.5)
        for (int h = 0; h < 4; ++h)
          if (free(h) > free(heading)) heading = h;
      actions.push_back(kAction[heading]);
      const auto b = static_cast<std::uint16_t>(kBeam[heading]);
      reads.push_back(
          {static_cast<std::uint16_t>((b + 71) % 72), b, static_cast<std::uint16_t>((b + 1) % 72)});
      std::sort(reads.back().begin(), reads.back().end());
      env.step(actions.back());
    }
    if (env.outcome() == forest::Outcome::Truncated)
      return trajectory_from_actions(c, seed, actions, reads);
  }
  throw std::runtime_error("no seed lasted 1200 steps");
}

const TrajectoryInput& episode() {
  static const TrajectoryInput input = long_episode();
  return input;
}

void BM_TrajectoryImage(benchmark::State& state) {
  const TrajectoryInput& input = episode();
  const auto backend = make_raster_backend();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const Image image = render_trajectory(input, {0, 0, 600}, *backend);
    bytes = encode_png(image).size();
  }
  state.counters["steps"] = static_cast<double>(input.steps.size());
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_TrajectoryImage)->Unit(benchmark::kMillisecond);

// Frames as --frames renders them (scene, raster, PNG at compression 1), 100 in sequence.
void BM_TrajectoryFrames100(benchmark::State& state) {
  const TrajectoryInput& input = episode();
  const auto backend = make_raster_backend();
  Image image;
  for (auto _ : state) {
    TrajectoryFrames frames(input, 0, 0, *backend);
    for (std::size_t k = 500; k < 600; ++k) {
      frames.render(k, image);
      benchmark::DoNotOptimize(encode_png(image, kFastPng).size());
    }
  }
  state.counters["per_frame_ms"] = benchmark::Counter(
      state.iterations() * 100 / 1000.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TrajectoryFrames100)->Unit(benchmark::kMillisecond);

std::string svg_of(const tpg::Agent& agent, GraphSubgraph subgraph) {
  GraphPictureOptions options;
  options.subgraph = subgraph;
  return render_graph(agent, options, GraphFormat::kSvg);
}

void BM_GraphSvgFixture(benchmark::State& state, const char* name) {
  const auto path = std::filesystem::path(TPGX_DEFAULT_FIXTURES) / name;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("GEGELATI fixtures not found");
    return;
  }
  const tpg::Agent agent = tpg::import_gegelati_dot(path);
  for (auto _ : state) benchmark::DoNotOptimize(svg_of(agent, GraphSubgraph::kAll).size());
  state.counters["teams"] = static_cast<double>(agent.teams.size());
}
BENCHMARK_CAPTURE(BM_GraphSvgFixture, full, "gegelati_full.dot")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GraphSvgFixture, init, "gegelati_init.dot")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GraphSvgFixture, best, "gegelati_best.dot")->Unit(benchmark::kMillisecond);

void BM_GraphSynthetic(benchmark::State& state) {
  const tpg::Agent agent =
      testkit::synthetic_agent(static_cast<std::uint32_t>(state.range(0)), 3);
  const GraphFormat format = state.range(1) ? GraphFormat::kPng : GraphFormat::kSvg;
  for (auto _ : state) benchmark::DoNotOptimize(render_graph(agent, {}, format).size());
}
// {teams, 0 = SVG / 1 = PNG}: 100 and 150 teams keep their labels (bounded passes); 400 is large.
BENCHMARK(BM_GraphSynthetic)
    ->Args({100, 0})
    ->Args({150, 0})
    ->Args({400, 0})
    ->Args({400, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
