// Picture commands: `dot` (the agent's graph as DOT, SVG or PNG, with a trace's usage or one
// decision's path) and `render` (a traced episode's trajectory image, or one frame per step).
// The trace and stats formats belong to explain/; the adapters below are the only code that
// reads them, turning them into render/'s own plain inputs.
#include <charconv>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/agent_input.hpp"
#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "cli/output_path.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/util/json_config.hpp"
#include "explain/program_formula.hpp"
#include "explain/prune.hpp"
#include "explain/stats.hpp"
#include "explain/stats_file.hpp"
#include "explain/trace.hpp"
#include "explain/trace_json.hpp"
#include "render/graph_dot.hpp"
#include "render/trajectory_image.hpp"
#include "webview/trace_trajectory.hpp"

namespace tpgx::cli {
namespace {

// --- adapters: explain/'s documents -> render/'s inputs -------------------------------------

// The trace of `path`, checked against the agent it is drawn on (when given).
explain::EpisodeTrace load_checked_trace(const std::string& path, const tpg::Agent* agent) {
  explain::EpisodeTrace trace = explain::load_trace(path);
  if (agent && !trace.agent_hash.empty() && trace.agent_hash != tpg::agent_hash(*agent))
    throw ConfigError(path + ": the trace was recorded with another agent (hash " +
                      trace.agent_hash + ")");
  return trace;
}

// The path of decision `step`: its visited teams and their winning edges.
render::GraphHighlight highlight_from_trace(const explain::EpisodeTrace& trace, std::size_t step,
                                            const std::string& origin) {
  if (step >= trace.steps.size())
    throw ConfigError("--step: " + std::to_string(step) + " is beyond " + origin + " (" +
                      std::to_string(trace.steps.size()) + " steps)");
  render::GraphHighlight h;
  for (const explain::TeamVisit& v : trace.path(step)) {
    h.teams.insert(v.team);
    h.edges.insert({v.team, v.winner});
  }
  return h;
}

// Win counts of every edge over the traced episode.
render::GraphUsage usage_from_trace(const explain::EpisodeTrace& trace, const tpg::Agent& agent) {
  render::GraphUsage usage;
  for (const auto& team : agent.teams) usage.edge_wins.emplace_back(team.edges.size(), 0);
  for (const explain::TeamVisit& v : trace.visits) {
    if (v.team >= usage.edge_wins.size() || v.winner >= usage.edge_wins[v.team].size())
      throw ConfigError("the trace visits team " + std::to_string(v.team) + " edge " +
                        std::to_string(v.winner) + ", which the agent does not have");
    ++usage.edge_wins[v.team][v.winner];
  }
  return usage;
}

// Win counts from a stats document (read and checked by explain/stats_file); its root is
// returned through `root`.
render::GraphUsage usage_from_stats(const std::string& path, const tpg::Agent& agent,
                                    std::size_t& root) {
  explain::StatsEdgeWins stats = explain::read_stats_edge_wins(path, agent);
  root = stats.root;
  render::GraphUsage usage;
  usage.edge_wins = std::move(stats.wins);
  return usage;
}

// --- commands ---------------------------------------------------------------------------------

struct DotOptions {
  std::string agent, output, trace, stats, subgraph;  // subgraph empty: what decided (below)
  std::optional<std::size_t> step, root;
  bool whole = false, formulas = false;
};

// The edges exact pruning keeps, from `root`: those interval arithmetic cannot rule out, and the
// teams they reach. What decides any decision of the agent, for a graph without a trace.
render::GraphUsage exact_pruned_edges(const tpg::Agent& agent, std::size_t root) {
  render::GraphUsage live;
  for (const auto& team : agent.teams) live.edge_wins.emplace_back(team.edges.size(), 1);
  for (const auto& [team, edge] : explain::interval_losers(agent)) live.edge_wins[team][edge] = 0;
  if (root >= agent.roots.size()) return live;  // render/ names the bad root
  std::vector<char> reached(agent.teams.size(), 0);
  std::vector<std::uint32_t> queue;
  if (agent.roots[root].is_team()) queue.push_back(agent.roots[root].index);
  for (std::size_t i = 0; i < queue.size(); ++i) {
    if (reached[queue[i]]) continue;
    reached[queue[i]] = 1;
    const auto& edges = agent.teams[queue[i]].edges;
    for (std::size_t e = 0; e < edges.size(); ++e)
      if (live.edge_wins[queue[i]][e] && edges[e].destination.is_team())
        queue.push_back(edges[e].destination.index);
  }
  for (std::size_t t = 0; t < agent.teams.size(); ++t)
    if (!reached[t]) std::fill(live.edge_wins[t].begin(), live.edge_wins[t].end(), 0);
  return live;
}

// Each program's formula, for DOT labels (definitions on their own lines).
std::vector<std::string> formula_labels(const tpg::Agent& agent) {
  const explain::InputNames names = explain::agent_input_names(agent);
  std::vector<std::string> labels;
  for (const tpg::Program& p : agent.programs) {
    const explain::FormulaText text =
        explain::formula_text(explain::program_formula(agent, p), names, false);
    std::string label;
    for (const auto& d : text.definitions) label += d.name + " = " + d.expression + "\\n";
    labels.push_back(label + "bid = " + text.bid);
  }
  return labels;
}

struct RenderOptions {
  std::string trace, output, frames, size;
  std::optional<std::size_t> step;
};

// "WxH", each side in [16, 8192].
std::pair<int, int> parse_size(const std::string& text) {
  const auto x = text.find('x');
  int w = 0, h = 0;
  const auto side = [&](std::string_view part, int& out) {
    const auto r = std::from_chars(part.data(), part.data() + part.size(), out);
    return r.ec == std::errc() && r.ptr == part.data() + part.size() && out >= 16 && out <= 8192;
  };
  const std::string_view all(text);
  if (x == std::string::npos || !side(all.substr(0, x), w) || !side(all.substr(x + 1), h))
    throw ConfigError("--size: '" + text + "' is not WxH with sides from 16 to 8192 pixels");
  return {w, h};
}

// render/ reports what does not fit as std::invalid_argument: for the tool, bad input (exit 2).
template <class F>
auto as_bad_input(const std::string& origin, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(origin + ": " + e.what());
  }
}

int run_dot(const DotOptions& o) {
  refuse_output_over_input(o.output, {o.agent, o.trace, o.stats});
  const tpg::Agent agent = load_agent_argument(o.agent);
  render::GraphPictureOptions options;
  if (o.whole && !o.subgraph.empty())
    throw ConfigError("dot: give --whole or --subgraph, not both");
  const std::string subgraph = o.whole ? "all" : o.subgraph.empty() ? "visited" : o.subgraph;
  options.subgraph =
      as_bad_input("--subgraph", [&] { return render::parse_graph_subgraph(subgraph); });
  as_bad_input("-o", [&] { return render::graph_format_from_path(o.output); });
  std::size_t recorded_root = 0;  // the root the trace or the stats came from
  if (!o.stats.empty()) options.usage = usage_from_stats(o.stats, agent, recorded_root);
  if (!o.trace.empty()) {
    const explain::EpisodeTrace trace = load_checked_trace(o.trace, &agent);
    if (trace.policy != explain::TracePolicy::kTpg)
      throw ConfigError(o.trace + ": the trace of a PPO model has no graph path");
    if (o.step) options.highlight = highlight_from_trace(trace, *o.step, o.trace);
    // What decided the episode: the edges that won in it (the default subgraph).
    options.visited = usage_from_trace(trace, agent);
    if (!options.usage) options.usage = options.visited;
    recorded_root = trace.root;
  }
  options.root = o.root.value_or(recorded_root);
  // Without an episode, what can decide at all: the exact-pruned view of the root's graph.
  if (options.subgraph == render::GraphSubgraph::kVisited && !options.visited && !options.usage)
    options.visited = exact_pruned_edges(agent, options.root);
  if (o.formulas) options.program_labels = formula_labels(agent);
  as_bad_input(o.agent, [&] { render::write_graph(agent, options, o.output); });
  return kOk;
}

int run_render(const RenderOptions& o) {
  refuse_output_over_input(o.output, {o.trace});
  if (o.output.empty() && o.frames.empty())
    throw ConfigError("render: give -o OUT.png, --frames DIR, or both");
  const render::TrajectoryInput input =
      webview::trajectory_from_trace(load_checked_trace(o.trace, nullptr));
  // Plain variables, not a structured binding: clang 14 cannot capture bindings in lambdas.
  const std::pair<int, int> size = o.size.empty() ? std::pair<int, int>{0, 0} : parse_size(o.size);
  const int w = size.first, h = size.second;
  if (!o.output.empty())
    as_bad_input(o.trace, [&] { render::write_trajectory_png(input, {w, h, o.step}, o.output); });
  if (!o.frames.empty()) {
    const std::size_t n = as_bad_input(
        o.trace, [&] { return render::write_trajectory_frames(input, w, h, o.frames); });
    std::cerr << "wrote " << n << " frames to " << o.frames << "\n";
  }
  return kOk;
}

void register_render_commands(CLI::App& app, Registry& registry) {
  auto d = std::make_shared<DotOptions>();
  CLI::App* dot =
      registry.add(app, "dot", "Draw an agent's graph (DOT, SVG or PNG by the output's extension)",
                   [d] { return run_dot(*d); });
  dot->add_option("AGENT", d->agent, "agent JSON or GEGELATI .dot file")
      ->required()
      ->check(CLI::ExistingFile);
  dot->add_option("-o,--output", d->output, "OUT.dot, OUT.svg or OUT.png")->required();
  dot->add_option("--subgraph", d->subgraph,
                  "visited (default: what decided: the edges that won in --trace or --stats, "
                  "else the edges exact pruning keeps), reachable (from --root) or all")
      ->check(CLI::IsMember({"reachable", "visited", "all"}));
  dot->add_flag("--whole", d->whole, "the whole graph (every team, every root)");
  dot->add_flag("--formulas", d->formulas,
                "label edges with their program as a formula instead of its summary");
  dot->add_option(
      "--root", d->root,
      "root index for --subgraph reachable (default: the trace's or stats' root, else 0)");
  auto* trace =
      dot->add_option("--trace", d->trace,
                      "trace: its episode's edge wins, or with --step one decision's path")
          ->check(CLI::ExistingFile);
  dot->add_option("--step", d->step, "decision whose path to highlight")
      ->check(integer_in(0, 2147483647))
      ->needs(trace);
  dot->add_option("--stats", d->stats, "stats document: edge width and colour by win count")
      ->check(CLI::ExistingFile);

  auto r = std::make_shared<RenderOptions>();
  CLI::App* ren =
      registry.add(app, "render", "Draw a traced episode: trajectory PNG, or one frame per step",
                   [r] { return run_render(*r); });
  ren->add_option("TRACE", r->trace, "trace JSON file")->required()->check(CLI::ExistingFile);
  ren->add_option("-o,--output", r->output, "OUT.png: the whole episode");
  ren->add_option(
      "--step", r->step,
      "decision shown: trees there, the UAV and its LiDAR fan (read beams highlighted)");
  ren->add_option("--frames", r->frames,
                  "DIR: frame_00000.png ... one per decision plus the end (replaced atomically)");
  ren->add_option("--size", r->size, "WxH in pixels (default: 40 px per metre)");
}

const CommandRegistrar kRenderCommands(60, register_render_commands);

}  // namespace
}  // namespace tpgx::cli
