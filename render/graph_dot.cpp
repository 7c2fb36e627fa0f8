#include "render/graph_dot.hpp"

#include <graphviz/cgraph.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <stdexcept>
#include <type_traits>

#include "core/tpg/program_analysis.hpp"
#include "core/util/atomic_file.hpp"
#include "render/colours.hpp"
#include "render/graph_layout.hpp"

namespace tpgx::render {
namespace {

using tpg::Agent;
using tpg::VertexRef;

constexpr std::size_t kMaxBeamItems = 4;  // beam items in a label before "+N"

// Concatenation by appending, numbers in decimal. (GCC 12 misreports `"text" + std::string` under
// -O2 as an overlapping memcpy, -Wrestrict, GCC bug 105329.)
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  const auto add = [&out](const auto& part) {
    if constexpr (std::is_integral_v<std::decay_t<decltype(part)>>)
      out += std::to_string(part);
    else
      out += part;
  };
  (add(parts), ...);
  return out;
}

void check_usage_fits(const Agent& agent, const GraphUsage& usage, const char* what) {
  const auto& wins = usage.edge_wins;
  if (wins.size() != agent.teams.size())
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(wins.size()) +
                                " teams, the agent " + std::to_string(agent.teams.size()));
  for (std::size_t t = 0; t < wins.size(); ++t)
    if (wins[t].size() != agent.teams[t].edges.size())
      throw std::invalid_argument(std::string(what) + " of team " + std::to_string(t) + " has " +
                                  std::to_string(wins[t].size()) + " edges, the agent " +
                                  std::to_string(agent.teams[t].edges.size()));
}

void check_fits(const Agent& agent, const GraphPictureOptions& options) {
  if (options.visited) check_usage_fits(agent, *options.visited, "the visited set");
  if (options.usage) {
    const auto& wins = options.usage->edge_wins;
    if (wins.size() != agent.teams.size())
      throw std::invalid_argument("usage has " + std::to_string(wins.size()) +
                                  " teams, the agent " + std::to_string(agent.teams.size()));
    for (std::size_t t = 0; t < wins.size(); ++t)
      if (wins[t].size() != agent.teams[t].edges.size())
        throw std::invalid_argument("usage of team " + std::to_string(t) + " has " +
                                    std::to_string(wins[t].size()) + " edges, the agent " +
                                    std::to_string(agent.teams[t].edges.size()));
  }
  if (options.highlight) {
    for (std::uint32_t t : options.highlight->teams)
      if (t >= agent.teams.size())
        throw std::invalid_argument("highlighted team " + std::to_string(t) + " does not exist");
    for (const EdgeKey& e : options.highlight->edges)
      if (e.team >= agent.teams.size() || e.edge >= agent.teams[e.team].edges.size())
        throw std::invalid_argument("highlighted edge " + std::to_string(e.edge) + " of team " +
                                    std::to_string(e.team) + " does not exist");
  }
}

void mark(GraphSelection& s, VertexRef v) {
  auto& flag = v.is_team() ? s.teams[v.index] : s.actions[v.index];
  flag = 1;
}

// Beam indices as ranges: 3,4,5,9 -> "b3-b5,b9"; after kMaxBeamItems items, "+N" more beams.
std::string beam_list(const std::vector<std::uint16_t>& beams) {
  std::string out;
  std::size_t items = 0, i = 0;
  while (i < beams.size()) {
    std::size_t j = i;
    while (j + 1 < beams.size() && beams[j + 1] == beams[j] + 1) ++j;
    if (items == kMaxBeamItems) {
      out += cat(",+", beams.size() - i);
      break;
    }
    if (items > 0) out += ',';
    out += cat("b", beams[i]);
    if (j > i) out += cat("-b", beams[j]);
    ++items;
    i = j + 1;
  }
  return out;
}

struct GraphCloser {
  void operator()(Agraph_t* g) const { agclose(g); }
};

void set(void* object, const char* name, const std::string& value) {
  agsafeset(object, const_cast<char*>(name), const_cast<char*>(value.c_str()),
            const_cast<char*>(""));
}

// Builds the picture's graph; caller holds graphviz_mutex().
class GraphBuilder {
 public:
  GraphBuilder(const Agent& agent, const GraphPictureOptions& options)
      : agent_(agent), options_(options), selection_(select_graph(agent, options)) {
    layout_ = choose_graph_layout(selection_.team_count, selection_.edges.size(),
                                  options.large_graph_teams);
    if (options.usage)
      for (const auto& team : options.usage->edge_wins)
        for (std::uint64_t w : team) max_wins_ = std::max(max_wins_, w);
    for (const EdgeKey& e : options.highlight ? options.highlight->edges : std::set<EdgeKey>{}) {
      const VertexRef d = agent.teams[e.team].edges[e.edge].destination;
      if (!d.is_team()) path_actions_.insert(d.index);
    }
  }

  const GraphLayout& layout() const { return layout_; }

  std::unique_ptr<Agraph_t, GraphCloser> build() {
    std::unique_ptr<Agraph_t, GraphCloser> graph(
        agopen(const_cast<char*>("tpg"), Agdirected, nullptr));
    Agraph_t* g = graph.get();
    apply_graph_layout(g, layout_);
    set(g, "id", "tpg");
    agattr(g, AGNODE, const_cast<char*>("fontname"), const_cast<char*>("Helvetica"));
    agattr(g, AGNODE, const_cast<char*>("fontsize"), const_cast<char*>("11"));
    agattr(g, AGEDGE, const_cast<char*>("fontname"), const_cast<char*>("Helvetica"));
    agattr(g, AGEDGE, const_cast<char*>("fontsize"), const_cast<char*>("9"));
    agattr(g, AGEDGE, const_cast<char*>("arrowsize"), const_cast<char*>("0.6"));

    std::vector<Agnode_t*> team_nodes(agent_.teams.size(), nullptr);
    std::vector<Agnode_t*> action_nodes(agent_.actions.size(), nullptr);
    for (std::uint32_t t = 0; t < agent_.teams.size(); ++t)
      if (selection_.teams[t]) team_nodes[t] = add_team(g, t);
    for (std::uint32_t a = 0; a < agent_.actions.size(); ++a)
      if (selection_.actions[a]) action_nodes[a] = add_action(g, a);
    for (const EdgeKey& key : selection_.edges) {
      const VertexRef d = agent_.teams[key.team].edges[key.edge].destination;
      add_edge(g, key, team_nodes[key.team],
               d.is_team() ? team_nodes[d.index] : action_nodes[d.index]);
    }
    return graph;
  }

 private:
  bool highlighting() const { return options_.highlight.has_value(); }

  // Programs are shared between edges: analyse each once.
  const std::string& summary(std::uint32_t program) {
    auto it = summaries_.find(program);
    if (it == summaries_.end()) {
      const bool formula =
          program < options_.program_labels.size() && !options_.program_labels[program].empty();
      const std::string label = formula ? cat("P", program, ": ", options_.program_labels[program])
                                        : program_summary(agent_, program);
      it = summaries_.emplace(program, label).first;
    }
    return it->second;
  }

  // Fill and outline: `fill` normally, red on a highlighted path, greyed beside one.
  void colour_node(Agnode_t* n, Rgba fill, bool on_path) const {
    Rgba line = palette::kEdge;
    if (on_path) {
      fill = palette::kPathFill;
      line = palette::kPath;
      set(n, "penwidth", "2.5");
    } else if (highlighting()) {
      line = palette::kOffPath;
      set(n, "fontcolor", hex_colour(palette::kOffPath));
    }
    set(n, "fillcolor", hex_colour(fill));
    set(n, "color", hex_colour(line));
  }

  Agnode_t* add_team(Agraph_t* g, std::uint32_t t) {
    const std::string name = cat("T", t);
    Agnode_t* n = agnode(g, const_cast<char*>(name.c_str()), 1);
    const bool root = std::find(agent_.roots.begin(), agent_.roots.end(),
                                VertexRef{VertexRef::kTeam, t}) != agent_.roots.end();
    const bool on_path = highlighting() && options_.highlight->teams.count(t);
    std::string label = cat(name, root ? "\\nroot" : "");
    if (options_.usage) {
      std::uint64_t visits = 0;
      for (std::uint64_t w : options_.usage->edge_wins[t]) visits += w;
      label += cat("\\n", visits, " visits");
    }
    set(n, "id", cat("team-", t));
    set(n, "class", cat("team", root ? " root" : "", on_path ? " on-path" : ""));
    set(n, "label", label);
    set(n, "shape", "ellipse");
    set(n, "style", "filled");
    set(n, "peripheries", root ? "2" : "1");
    colour_node(n, root ? palette::kRootFill : palette::kTeamFill, on_path);
    return n;
  }

  Agnode_t* add_action(Agraph_t* g, std::uint32_t a) {
    const tpg::ActionVertex& action = agent_.actions[a];
    const std::string name = cat("A", a);
    Agnode_t* n = agnode(g, const_cast<char*>(name.c_str()), 1);
    const bool on_path = path_actions_.count(a) > 0;
    set(n, "id", cat("action-", a));
    set(n, "class", cat("action action-id-", action.id, on_path ? " on-path" : ""));
    set(n, "label", action.label.empty() ? cat("action ", action.id) : action.label);
    set(n, "shape", "box");
    set(n, "style", "rounded,filled");
    colour_node(n, palette::kActionFill, on_path);
    return n;
  }

  void add_edge(Agraph_t* g, const EdgeKey& key, Agnode_t* from, Agnode_t* to) {
    const std::uint32_t program = agent_.teams[key.team].edges[key.edge].program;
    const std::string suffix = cat(key.team, "-", key.edge);
    const std::string name = cat("e", suffix);
    Agedge_t* e = agedge(g, from, to, const_cast<char*>(name.c_str()), 1);
    const bool on_path = highlighting() && options_.highlight->edges.count(key);
    std::string label = summary(program);
    std::string cls = cat("program-", program);  // Graphviz puts "edge" first
    Rgba colour = palette::kEdge;
    double width = 1;
    std::string style;
    if (options_.usage) {
      const std::uint64_t wins = options_.usage->wins(key);
      label += cat("\\n", wins, wins == 1 ? " win" : " wins");
      if (wins == 0) {
        style = "dashed";
        colour = palette::kNeverWon;
        cls += " never-won";
      } else {
        // Logarithmic: win counts span orders of magnitude between the root and the leaves.
        const double t = max_wins_ > 1 ? std::log1p(static_cast<double>(wins)) /
                                             std::log1p(static_cast<double>(max_wins_))
                                       : 1.0;
        colour = mix(palette::kUsageLow, palette::kUsageHigh, t);
        width = 1 + 4 * t;
      }
    }
    if (on_path) {
      colour = palette::kPath;
      width = std::max(width, 3.0);
      cls += " on-path";
    } else if (highlighting()) {
      colour = palette::kOffPath;
    }
    char width_text[16];
    std::snprintf(width_text, sizeof width_text, "%.2f", width);
    set(e, "id", cat("edge-", suffix));
    set(e, "class", cls);
    set(e, layout_.edge_labels ? "label" : "tooltip", label);
    set(e, "color", hex_colour(colour));
    set(e, "fontcolor",
        hex_colour(highlighting() && !on_path ? palette::kOffPath : palette::kEdge));
    set(e, "penwidth", width_text);
    if (!style.empty()) set(e, "style", style);
  }

  const Agent& agent_;
  const GraphPictureOptions& options_;
  GraphSelection selection_;
  GraphLayout layout_;
  std::uint64_t max_wins_ = 0;
  std::set<std::uint32_t> path_actions_;
  std::map<std::uint32_t, std::string> summaries_;
};

const char* gvc_format(GraphFormat format) { return format == GraphFormat::kSvg ? "svg" : "png"; }

}  // namespace

GraphSubgraph parse_graph_subgraph(std::string_view text) {
  if (text == "reachable") return GraphSubgraph::kReachable;
  if (text == "visited") return GraphSubgraph::kVisited;
  if (text == "all") return GraphSubgraph::kAll;
  throw std::invalid_argument("unknown subgraph '" + std::string(text) +
                              "' (expected reachable, visited or all)");
}

GraphSelection select_graph(const Agent& agent, const GraphPictureOptions& options) {
  check_fits(agent, options);
  GraphSelection s;
  s.teams.assign(agent.teams.size(), 0);
  s.actions.assign(agent.actions.size(), 0);
  const auto all_edges_of_marked_teams = [&] {
    for (std::uint32_t t = 0; t < agent.teams.size(); ++t)
      if (s.teams[t])
        for (std::uint32_t e = 0; e < agent.teams[t].edges.size(); ++e) s.edges.push_back({t, e});
  };
  switch (options.subgraph) {
    case GraphSubgraph::kAll:
      s.teams.assign(agent.teams.size(), 1);
      s.actions.assign(agent.actions.size(), 1);
      all_edges_of_marked_teams();
      break;
    case GraphSubgraph::kReachable: {
      if (options.root >= agent.roots.size())
        throw std::invalid_argument("root " + std::to_string(options.root) +
                                    " does not exist (the agent has " +
                                    std::to_string(agent.roots.size()) + " roots)");
      std::deque<VertexRef> queue{agent.roots[options.root]};
      mark(s, queue.front());
      while (!queue.empty()) {
        const VertexRef v = queue.front();
        queue.pop_front();
        if (!v.is_team()) continue;
        for (const tpg::Edge& e : agent.teams[v.index].edges) {
          const VertexRef d = e.destination;
          if ((d.is_team() ? s.teams[d.index] : s.actions[d.index]) == 0) {
            mark(s, d);
            queue.push_back(d);
          }
        }
      }
      all_edges_of_marked_teams();
      break;
    }
    case GraphSubgraph::kVisited: {
      if (!options.visited && !options.usage && !options.highlight)
        throw std::invalid_argument("the visited subgraph needs usage statistics or a path");
      const std::optional<GraphUsage>& shown = options.visited ? options.visited : options.usage;
      for (std::uint32_t t = 0; t < agent.teams.size(); ++t)
        for (std::uint32_t e = 0; e < agent.teams[t].edges.size(); ++e) {
          const EdgeKey key{t, e};
          const bool used = (shown && shown->wins(key) > 0) ||
                            (options.highlight && options.highlight->edges.count(key));
          if (!used) continue;
          s.edges.push_back(key);
          s.teams[t] = 1;
          mark(s, agent.teams[t].edges[e].destination);
        }
      if (options.highlight)
        for (std::uint32_t t : options.highlight->teams) s.teams[t] = 1;
      break;
    }
  }
  s.team_count = static_cast<std::size_t>(std::count(s.teams.begin(), s.teams.end(), 1));
  return s;
}

std::string program_summary(const Agent& agent, std::uint32_t program) {
  const tpg::ProgramAnalysis analysis = tpg::analyse_program(agent, agent.programs.at(program));
  std::string out = cat("P", program, " · ", analysis.effective_count,
                        analysis.effective_count == 1 ? " line" : " lines");
  if (!analysis.read_set.empty()) out += cat(" · ", beam_list(analysis.read_set));
  return out;
}

GraphFormat graph_format_from_path(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".dot" || ext == ".gv") return GraphFormat::kDot;
  if (ext == ".svg") return GraphFormat::kSvg;
  if (ext == ".png") return GraphFormat::kPng;
  throw std::invalid_argument(path.string() + ": unknown picture format '" + ext +
                              "' (expected .dot, .svg or .png)");
}

std::string render_graph(const Agent& agent, const GraphPictureOptions& options,
                         GraphFormat format) {
  std::lock_guard<std::mutex> lock(graphviz_mutex());
  GraphBuilder builder(agent, options);
  auto graph = builder.build();
  if (format == GraphFormat::kDot) return graph_to_dot_text(graph.get());
  return layout_and_render(graph.get(), builder.layout(), gvc_format(format));
}

void write_graph(const Agent& agent, const GraphPictureOptions& options,
                 const std::filesystem::path& path) {
  write_file_atomic(path, render_graph(agent, options, graph_format_from_path(path)));
}

}  // namespace tpgx::render
