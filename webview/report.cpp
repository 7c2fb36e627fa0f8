#include "webview/report.hpp"

#include <algorithm>
#include <set>

#include "core/tpg/agent_file.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/rng.hpp"
#include "explain/answer.hpp"
#include "explain/attribution.hpp"
#include "explain/importance.hpp"
#include "explain/ppo_attribution.hpp"
#include "explain/ppo_trace.hpp"
#include "explain/robustness.hpp"
#include "explain/trace.hpp"
#include "explain/whatif.hpp"
#include "render/graph_dot.hpp"
#include "render/importance_chart.hpp"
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
constexpr const char* kWholeGraphFile = "graph-whole.svg";
constexpr const char* kImportanceFile = "importance.svg";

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

// Edge wins shaped like the agent's teams: over the statistics' episodes, or over the trace.
render::GraphUsage usage_of(const tpg::Agent& agent, const explain::UsageStats& stats) {
  render::GraphUsage usage;
  for (std::uint32_t t = 0; t < agent.teams.size(); ++t) {
    const auto first = stats.edge_wins.begin() + stats.edge_first[t];
    usage.edge_wins.emplace_back(first,
                                 first + static_cast<std::ptrdiff_t>(agent.teams[t].edges.size()));
  }
  return usage;
}
render::GraphUsage usage_of(const tpg::Agent& agent, const explain::EpisodeTrace& trace) {
  render::GraphUsage usage;
  for (const auto& team : agent.teams) usage.edge_wins.emplace_back(team.edges.size(), 0);
  for (const explain::TeamVisit& v : trace.visits) ++usage.edge_wins[v.team][v.winner];
  return usage;
}

// The SVG from its <svg> element on: the XML prolog and doctype are for files, not pages.
std::string svg_element(const std::string& svg) {
  const auto start = svg.find("<svg");
  return start == std::string::npos ? svg : svg.substr(start);
}

// The default graph (what decided the episode: the edges that won in it and their ends) and
// the whole graph the root reaches, both with edge widths by `usage`.
void add_graphs(const tpg::Agent& agent, std::uint32_t root, const explain::EpisodeTrace& trace,
                const render::GraphUsage& usage, ReportParts& parts, ReportFiles& out) {
  render::GraphPictureOptions options;
  options.root = root;
  options.usage = usage;
  options.subgraph = render::GraphSubgraph::kVisited;
  options.visited = usage_of(agent, trace);
  std::string visited = render::render_graph(agent, options, render::GraphFormat::kSvg);
  parts.graph_teams = render::select_graph(agent, options).team_count;
  options.subgraph = render::GraphSubgraph::kReachable;
  options.visited.reset();
  std::string whole = render::render_graph(agent, options, render::GraphFormat::kSvg);
  parts.whole_graph_teams = render::select_graph(agent, options).team_count;
  parts.graph_kind = "the teams and edges that decided this episode (every edge that won)";
  parts.graph_svg = svg_element(visited);
  parts.whole_graph_svg = svg_element(whole);
  out.files.emplace_back(kGraphFile, std::move(visited));
  out.files.emplace_back(kWholeGraphFile, std::move(whole));
}

render::ImportanceChartInput importance_input(const explain::BeamImportance& m,
                                              const explain::InputNames& names, bool polar) {
  render::ImportanceChartInput in;
  const std::size_t n = m.sum_abs_shapley.size();
  for (std::size_t b = 0; b < n; ++b) {
    in.labels.push_back(names.label(b));
    in.mean_abs.push_back(m.mean_abs_shapley(b));
  }
  in.top = m.top_beam;
  in.decisions = m.decisions;
  in.samples = m.samples;
  in.polar = polar;
  if (!polar) in.value_label = "input value";
  return in;
}

void add_importance(const explain::BeamImportance& m, const explain::InputNames& names, bool polar,
                    std::string scope, ReportParts& parts, ReportFiles& out) {
  std::string svg = render::importance_svg(importance_input(m, names, polar));
  parts.importance_svg = svg_element(svg);
  parts.importance_scope = std::move(scope);
  out.files.emplace_back(kImportanceFile, std::move(svg));
}

std::vector<explain::StepExplanation> explain_steps(const tpg::Agent& agent,
                                                    const explain::EpisodeTrace& trace,
                                                    const std::vector<std::size_t>& steps) {
  std::vector<explain::StepExplanation> explanations;
  explanations.reserve(steps.size());
  for (std::size_t k : steps) explanations.push_back(explain::explain_step(&agent, trace, k));
  return explanations;
}

std::vector<std::size_t> fragile_indices(const std::vector<explain::FragileStep>& fragile) {
  std::vector<std::size_t> out;
  for (const explain::FragileStep& f : fragile) out.push_back(f.step);
  return out;
}

// What the PPO model does at every step of `trace` and why: Integrated Gradients everywhere,
// Shapley values at `shapley_steps`.
PpoPart ppo_part(const ppo::PpoModel& model, const std::string& origin,
                 const explain::EpisodeTrace& trace, const std::vector<std::size_t>& shapley_steps,
                 bool compare) {
  PpoPart p;
  p.origin = origin;
  p.hash = explain::ppo_model_hash(model);
  p.compare = compare;
  explain::PpoPolicyProbe probe(model);
  const std::set<std::size_t> with_shapley(shapley_steps.begin(), shapley_steps.end());
  const explain::InputNames names = explain::trace_input_names(trace);
  for (std::size_t k = 0; k < trace.steps.size(); ++k) {
    explain::PpoAttributionOptions o;
    o.shapley = with_shapley.count(k) > 0;
    const explain::PpoAttribution a =
        explain::attribute_ppo(probe, trace.observation(k).data(), o,
                               hash_seq({trace.seed, static_cast<std::uint64_t>(k)}));
    p.actions.push_back(a.action);
    p.runner_ups.push_back(a.runner_up);
    p.margins.push_back(a.value);
    p.attributed.push_back(k);
    p.answers.push_back(explain::ppo_answer(trace, k, a, names));
    p.attributions.push_back(a);
  }
  return p;
}

// The TPG decisions the page explains (the fragile ones, then evenly spaced others up to the
// cap), each with its answer paragraph (which states the step's certified radius when
// `robustness` has it). Returns the fragile steps.
std::vector<std::size_t> explain_tpg_steps(const tpg::Agent& agent,
                                           const explain::EpisodeTrace& trace,
                                           const ReportOptions& o, const explain::InputNames& names,
                                           const explain::RobustnessSummary* robustness,
                                           ReportParts& parts) {
  parts.fragile = explain::fragile_steps(trace, o.fragile_count);
  std::vector<std::size_t> fragile = fragile_indices(parts.fragile);
  parts.explanations = explain_steps(
      agent, trace, explained_steps(trace.steps.size(), fragile, o.explained_steps_cap));
  for (const explain::StepExplanation& e : parts.explanations) {
    std::optional<double> radius;
    if (robustness && e.step < robustness->steps.size()) radius = robustness->steps[e.step].radius;
    parts.answers.push_back(explain::answer_decision(trace, e, names, radius));
  }
  return fragile;
}

ReportFiles finish(const ReportParts& parts, ReportFiles out) {
  out.files.insert(out.files.begin(), {{"index.html", index_html(report_data(parts))},
                                       {"report.js", std::string(embedded_asset("report.js"))},
                                       {"report.css", std::string(embedded_asset("report.css"))}});
  return out;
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

ReportFiles build_report(const tpg::Agent& agent, const env::EnvConfig& config,
                         const ReportOptions& o) {
  const explain::EpisodeTrace trace = explain::trace_episode(agent, config, o.seed, o.root);
  const SeedRange seeds = o.stats_seeds.value_or(SeedRange{o.seed, o.seed});
  const explain::UsageStats stats = explain::collect_stats(agent, config, seeds, o.root);
  ReportParts parts(trace);
  parts.agent = &agent;
  parts.agent_origin = o.agent_origin;
  parts.stats = &stats;
  // The timeline strip's data (webview/report_timeline.hpp).
  std::optional<explain::RobustnessSummary> robustness;
  if (o.robustness) robustness = explain::certify_episode(agent, trace);
  std::optional<explain::WhatifResult> whatif;
  const bool collision = trace.outcome == forest::Outcome::Collision;
  // What-if rollouts and the trajectory picture are the forest's own (the environment seam's
  // drawing side, docs/architecture.md): another environment's report leaves them out.
  const bool forest = config.is_forest();
  if (o.whatif == ReportOptions::Whatif::kOn) (void)config.require_forest("report --whatif on");
  if (o.whatif == ReportOptions::Whatif::kOn ||
      (o.whatif == ReportOptions::Whatif::kAuto && collision && forest)) {
    explain::WhatifOptions w;
    w.hold = o.whatif_hold;
    w.threads = o.threads;
    whatif = explain::whatif(agent, trace, w);
  }
  parts.robustness = robustness ? &*robustness : nullptr;
  parts.whatif = whatif ? &*whatif : nullptr;
  const explain::InputNames names = explain::trace_input_names(trace);
  const std::vector<std::size_t> fragile =
      explain_tpg_steps(agent, trace, o, names, parts.robustness, parts);

  ReportFiles out;
  out.steps = trace.steps.size();
  out.explained_steps = parts.explanations.size();
  std::optional<std::string> png;
  if (forest) {
    auto [image, view] = trajectory_png(trace);
    parts.image.emplace(kImageFile, view);
    png = std::move(image);
  } else {
    parts.notes.push_back(std::string("A ") + env::kind_name(config.kind()) +
                          " episode: the trajectory picture and the what-if rollouts are the "
                          "drone forest's and are left out.");
  }
  add_graphs(agent, o.root, trace, usage_of(agent, stats), parts, out);
  const bool episode_only = seeds.first == o.seed && seeds.last == o.seed &&
                            parts.explanations.size() == trace.steps.size();
  // One scan is drawn as a rose; wider observations (previous scan, sector minima) as bars.
  const bool one_scan = config.observation_size() == config.scan_size();
  if (episode_only)
    add_importance(
        explain::importance_of(trace.observation_size, parts.explanations, trace.steps.size()),
        names, one_scan, "the decisions of this episode", parts, out);
  else
    add_importance(
        explain::collect_importance(agent, config, seeds, o.root), names, one_scan,
        "the decisions of seeds " + std::to_string(seeds.first) + ".." + std::to_string(seeds.last),
        parts, out);
  std::optional<PpoPart> ppo;
  if (o.compare) {
    ppo = ppo_part(*o.compare, o.compare_origin, trace,
                   explained_steps(trace.steps.size(), fragile, o.ppo_shapley_steps), true);
    parts.ppo = &*ppo;
  }
  if (png) out.files.emplace_back(kImageFile, std::move(*png));
  return finish(parts, std::move(out));
}

ReportFiles build_ppo_report(const ppo::PpoModel& model, const env::EnvConfig& config,
                             const ReportOptions& o) {
  const explain::EpisodeTrace trace =
      explain::trace_ppo_episode(model, config.require_forest("a PPO report"), o.seed);
  ReportParts parts(trace);
  parts.agent_origin = o.agent_origin;
  parts.notes.push_back(
      "A PPO model is a neural network: it has no graph, teams, bids or programs, so those "
      "panels are left out; its decisions are explained by Integrated Gradients and sampled "
      "Shapley values of the chosen action's logit margin.");
  std::vector<std::size_t> fragile;
  for (const explain::PpoFragileStep& f : explain::ppo_fragile_steps(trace, o.fragile_count)) {
    fragile.push_back(f.step);
    parts.fragile.push_back({f.step, f.margin, 0, f.action_id, f.action_label});
  }
  const PpoPart ppo =
      ppo_part(model, o.agent_origin, trace,
               explained_steps(trace.steps.size(), fragile, o.ppo_shapley_steps), false);
  parts.ppo = &ppo;
  ReportFiles out;
  out.steps = trace.steps.size();
  out.explained_steps = ppo.attributed.size();
  auto [png, view] = trajectory_png(trace);
  parts.image.emplace(kImageFile, view);
  out.files.emplace_back(kImageFile, std::move(png));
  return finish(parts, std::move(out));
}

ReportFiles build_observation_report(const tpg::Agent& agent, const ObservationTable& table,
                                     const ReportOptions& o) {
  const explain::EpisodeTrace trace = explain::trace_observations(agent, table, o.root);
  ReportParts parts(trace);
  parts.agent = &agent;
  parts.agent_origin = o.agent_origin;
  parts.notes.push_back(
      "Decisions on recorded observations, one step per row: there is no simulator behind "
      "them, so the trajectory, the LiDAR fan, the what-if rollouts and the usage statistics "
      "over episodes are left out. Inputs are named x0, x1, ...; attribution removes an input "
      "by setting it to 1.0 and thresholds are searched in [0, 1], as for the drone forest.");
  const explain::InputNames names = explain::trace_input_names(trace);
  explain_tpg_steps(agent, trace, o, names, nullptr, parts);
  ReportFiles out;
  out.steps = trace.steps.size();
  out.explained_steps = parts.explanations.size();
  const render::GraphUsage usage = usage_of(agent, trace);
  add_graphs(agent, o.root, trace, usage, parts, out);
  add_importance(
      explain::importance_of(trace.observation_size, parts.explanations, parts.explanations.size()),
      names, false, "the explained rows", parts, out);
  return finish(parts, std::move(out));
}

void write_report_files(const ReportFiles& report, const std::filesystem::path& dir) {
  write_directory_atomic(dir, [&](const std::filesystem::path& tmp) {
    for (const auto& [name, content] : report.files) write_file_atomic(tmp / name, content);
  });
}

// Replacing `dir` deletes what it holds: only a previous report (its files, nothing else) or an
// empty directory may go without --force.
void check_report_directory(const std::filesystem::path& dir) {
  const std::set<std::string> ours = {"index.html", "report.js",     "report.css",   kGraphFile,
                                      kImageFile,   kWholeGraphFile, kImportanceFile};
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return;  // absent (or a file: refused on write)
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!ours.count(name) || !entry.is_regular_file(ec))
      throw ConfigError(dir.string() + ": -o: the directory holds " + name +
                        ", which no report writes: refusing to replace it (choose another "
                        "directory, or --force)");
  }
}

ReportFiles write_report(const tpg::Agent& agent, const env::EnvConfig& config,
                         const ReportOptions& options, const std::filesystem::path& dir) {
  if (!options.replace_foreign) check_report_directory(dir);
  ReportFiles report = build_report(agent, config, options);
  write_report_files(report, dir);
  return report;
}

}  // namespace tpgx::webview
