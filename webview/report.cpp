#include "webview/report.hpp"

#include <algorithm>
#include <set>

#include "core/tpg/agent_file.hpp"
#include "core/util/atomic_file.hpp"
#include "explain/attribution.hpp"
#include "explain/robustness.hpp"
#include "explain/trace.hpp"
#include "explain/whatif.hpp"
#include "render/graph_dot.hpp"
#include "render/png_writer.hpp"
#include "render/raster_backend.hpp"
#include "render/trajectory_scene.hpp"
#include "webview/report_data.hpp"
#include "webview/report_page.hpp"
#include "webview/trace_trajectory.hpp"

namespace tpgx::webview {
namespace {

constexpr const char* kImageFile = "trajectory.png";
constexpr const char* kGraphFile = "graph.svg";

// The whole episode's picture (no step shown: the page marks the current position itself).
std::pair<std::string, render::Viewport> trajectory_png(const explain::EpisodeTrace& trace) {
  const render::TrajectoryInput input = trajectory_from_trace(trace);
  render::EpisodeReplay replay(input);
  const render::Scene scene = render::build_trajectory_scene(input, replay, {});
  const auto backend = render::make_raster_backend();
  render::Image image;
  backend->draw(scene, image);
  return {render::encode_png(image), scene.view};
}

// Edge wins over the statistics' episodes, shaped like the agent's teams.
render::GraphUsage graph_usage(const tpg::Agent& agent, const explain::UsageStats& stats) {
  render::GraphUsage usage;
  for (std::uint32_t t = 0; t < agent.teams.size(); ++t) {
    const auto first = stats.edge_wins.begin() + stats.edge_first[t];
    usage.edge_wins.emplace_back(first,
                                 first + static_cast<std::ptrdiff_t>(agent.teams[t].edges.size()));
  }
  return usage;
}

// The reachable graph with edge widths by win count.
std::string graph_svg(const tpg::Agent& agent, const ReportOptions& o,
                      const explain::UsageStats& stats) {
  render::GraphPictureOptions options;
  options.subgraph = render::GraphSubgraph::kReachable;
  options.root = o.root;
  options.usage = graph_usage(agent, stats);
  return render::render_graph(agent, options, render::GraphFormat::kSvg);
}

// The SVG from its <svg> element on: the XML prolog and doctype are for files, not pages.
std::string svg_element(const std::string& svg) {
  const auto start = svg.find("<svg");
  return start == std::string::npos ? svg : svg.substr(start);
}

}  // namespace

std::size_t ReportFiles::bytes() const {
  std::size_t total = 0;
  for (const auto& [name, content] : files) total += content.size();
  return total;
}

std::vector<std::size_t> explained_steps(std::size_t steps, const std::vector<std::size_t>& fragile,
                                         std::size_t cap) {
  std::set<std::size_t> chosen;
  if (steps <= cap) {
    for (std::size_t k = 0; k < steps; ++k) chosen.insert(k);
  } else {
    for (std::size_t k : fragile)
      if (k < steps) chosen.insert(k);
    for (std::size_t i = 0; i < cap; ++i) chosen.insert(cap == 1 ? 0 : i * (steps - 1) / (cap - 1));
  }
  return {chosen.begin(), chosen.end()};
}

ReportFiles build_report(const tpg::Agent& agent, const forest::ForestConfig& config,
                         const ReportOptions& o) {
  const explain::EpisodeTrace trace = explain::trace_episode(agent, config, o.seed, o.root);
  const SeedRange seeds = o.stats_seeds.value_or(SeedRange{o.seed, o.seed});
  const explain::UsageStats stats = explain::collect_stats(agent, config, seeds, o.root);
  const std::vector<explain::FragileStep> fragile = explain::fragile_steps(trace, o.fragile_count);

  std::vector<std::size_t> fragile_indices;
  fragile_indices.reserve(fragile.size());
  for (const explain::FragileStep& f : fragile) fragile_indices.push_back(f.step);
  std::vector<explain::StepExplanation> explanations;
  for (std::size_t k : explained_steps(trace.steps.size(), fragile_indices, o.explained_steps_cap))
    explanations.push_back(explain::explain_step(&agent, trace, k));

  // The timeline strip's data (webview/report_timeline.hpp).
  std::optional<explain::RobustnessSummary> robustness;
  if (o.robustness) robustness = explain::certify_episode(agent, trace);
  std::optional<explain::WhatifResult> whatif;
  const bool collision = trace.outcome == forest::Outcome::Collision;
  if (o.whatif == ReportOptions::Whatif::kOn ||
      (o.whatif == ReportOptions::Whatif::kAuto && collision)) {
    explain::WhatifOptions w;
    w.hold = o.whatif_hold;
    w.threads = o.threads;
    whatif = explain::whatif(agent, trace, w);
  }

  auto [png, view] = trajectory_png(trace);
  std::string svg = graph_svg(agent, o, stats);
  const ReportParts parts{agent,
                          o.agent_origin,
                          trace,
                          stats,
                          fragile,
                          explanations,
                          kImageFile,
                          view,
                          svg_element(svg),
                          robustness ? &*robustness : nullptr,
                          whatif ? &*whatif : nullptr};
  ReportFiles out;
  out.steps = trace.steps.size();
  out.explained_steps = explanations.size();
  out.files.emplace_back("index.html", index_html(report_data(parts)));
  out.files.emplace_back("report.js", std::string(embedded_asset("report.js")));
  out.files.emplace_back("report.css", std::string(embedded_asset("report.css")));
  out.files.emplace_back(kGraphFile, std::move(svg));
  out.files.emplace_back(kImageFile, std::move(png));
  return out;
}

ReportFiles write_report(const tpg::Agent& agent, const forest::ForestConfig& config,
                         const ReportOptions& options, const std::filesystem::path& dir) {
  ReportFiles report = build_report(agent, config, options);
  write_directory_atomic(dir, [&](const std::filesystem::path& tmp) {
    for (const auto& [name, content] : report.files) write_file_atomic(tmp / name, content);
  });
  return report;
}

}  // namespace tpgx::webview
