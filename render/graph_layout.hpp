#pragma once
// Laying out and rendering a libcgraph graph through libgvc (no `dot` process), and the choice of
// layout settings that stay fast on large graphs. Graphviz keeps global state and is not
// thread-safe: every use, from building a graph to freeing it, holds graphviz_mutex().
#include <cstddef>
#include <string>

#include "core/util/graphviz_lock.hpp"

struct Agraph_s;  // Graphviz's Agraph_t

namespace tpgx::render {

// Every libcgraph / libgvc call holds tpgx::graphviz_mutex() (core/util/graphviz_lock.hpp).

// How much of dot's optimisation a graph can afford.
enum class LayoutTier {
  kDefault,  // dot as it comes: small graphs (up to kBoundedEdges labelled edges)
  kBounded,  // bounded network-simplex and crossing-minimisation passes, labels kept
  kLarge,    // above the team threshold: fewer passes still, straight edges, summaries in tooltips
};
inline constexpr std::size_t kBoundedEdges = 200;

// How a graph is laid out. Edge labels become virtual nodes in dot and dominate its cost on large
// graphs; the bounded passes (nslimit, mclimit) keep a 400-team graph to about a second of layout.
struct GraphLayout {
  const char* engine = "dot";
  LayoutTier tier = LayoutTier::kDefault;
  bool edge_labels = true;
};

GraphLayout choose_graph_layout(std::size_t teams, std::size_t edges, std::size_t threshold_teams);

// Sets the graph attributes of `layout` on `graph` (call before adding nodes and edges, so that
// the attribute defaults exist). Caller holds graphviz_mutex().
void apply_graph_layout(Agraph_s* graph, const GraphLayout& layout);

// The DOT text of `graph`. Caller holds graphviz_mutex().
std::string graph_to_dot_text(Agraph_s* graph);

// Lays `graph` out with `layout.engine` and renders `format` ("svg", "png", ...) into memory.
// Throws std::runtime_error when Graphviz fails. Caller holds graphviz_mutex().
std::string layout_and_render(Agraph_s* graph, const GraphLayout& layout, const char* format);

}  // namespace tpgx::render
