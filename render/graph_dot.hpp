#pragma once
// Readable pictures of an agent's graph: team nodes (T<n>, roots marked), one node per action
// vertex labelled with its action, edges labelled with their program's summary ("P12 · 3 lines ·
// b18,b20"); optionally usage (edge width and colour by win count, never-winning edges dashed)
// and a highlighted decision path. Built with libcgraph, laid out and rendered with libgvc.
//
// Stable ids for web pages (SVG `id` and `class` attributes; Graphviz writes '-' as "&#45;", which
// the DOM reads back as '-', and puts its own "node" / "edge" class first):
//   team node    id "team-<t>"       class "node team" (+ " root", " on-path")
//   action node  id "action-<a>"     class "node action action-id-<id>" (+ " on-path"); a = vertex
//   index edge         id "edge-<t>-<e>"   class "edge program-<p>" (+ " never-won", " on-path")
#include <compare>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/tpg/agent.hpp"

namespace tpgx::render {

// Which part of the graph a picture shows.
enum class GraphSubgraph {
  kReachable,  // what one root reaches (default: the first root)
  kVisited,    // edges that won at least once (`visited`, else usage), or the highlighted path,
               // and their ends
  kAll,
};
// "reachable", "visited", "all". Throws std::invalid_argument naming the text otherwise.
GraphSubgraph parse_graph_subgraph(std::string_view text);

// An edge of the agent: edge `edge` of team `team`.
struct EdgeKey {
  std::uint32_t team = 0, edge = 0;
  // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 misreads a defaulted <=>
  auto operator<=>(const EdgeKey&) const = default;
};

// How often each edge won its team's auction (over an episode, a run, a test set...).
struct GraphUsage {
  std::vector<std::vector<std::uint64_t>> edge_wins;  // [team][edge], shaped like Agent::teams
  std::uint64_t wins(EdgeKey key) const { return edge_wins[key.team][key.edge]; }
};

// One decision's path: the teams it visited and the edge that won in each.
struct GraphHighlight {
  std::set<std::uint32_t> teams;
  std::set<EdgeKey> edges;
};

struct GraphPictureOptions {
  GraphSubgraph subgraph = GraphSubgraph::kReachable;
  std::size_t root = 0;  // index into Agent::roots, for kReachable
  std::optional<GraphUsage> usage;
  // For kVisited: the edges drawn are those with a nonzero count here (e.g. one episode's wins,
  // or the edges exact pruning keeps), while `usage` still sets widths and labels. Default: usage.
  std::optional<GraphUsage> visited;
  std::optional<GraphHighlight> highlight;
  // Edge labels: the program's formula (explain/'s text, given per program) instead of its
  // summary; a program without one (empty, or beyond the vector) keeps its summary.
  std::vector<std::string> program_labels;
  std::size_t large_graph_teams = 150;  // above this many teams shown: LayoutTier::kLarge
};

// What a picture shows: per team / action vertex whether it is drawn, and the drawn edges in
// (team, edge) order.
struct GraphSelection {
  std::vector<char> teams, actions;
  std::vector<EdgeKey> edges;
  std::size_t team_count = 0;
};

// Throws std::invalid_argument when the root index is out of range, the usage or highlight does
// not fit the agent, or kVisited has neither usage nor highlight.
GraphSelection select_graph(const tpg::Agent& agent, const GraphPictureOptions& options);

// A compact edge label: "P12 · 3 lines · b18-b20,b31" (beam lists longer than a few items end
// in "+N").
std::string program_summary(const tpg::Agent& agent, std::uint32_t program);

enum class GraphFormat { kDot, kSvg, kPng };
// By extension: .dot / .gv, .svg, .png. Throws std::invalid_argument naming the path otherwise.
GraphFormat graph_format_from_path(const std::filesystem::path& path);

// The picture as bytes: DOT text (not laid out), SVG or PNG. Deterministic: the same input gives
// the same bytes. Throws as select_graph, and std::runtime_error when Graphviz fails.
std::string render_graph(const tpg::Agent& agent, const GraphPictureOptions& options,
                         GraphFormat format);
// render_graph in the format of `path`'s extension, written atomically.
void write_graph(const tpg::Agent& agent, const GraphPictureOptions& options,
                 const std::filesystem::path& path);

}  // namespace tpgx::render
