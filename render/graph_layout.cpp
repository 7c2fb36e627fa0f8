#include "render/graph_layout.hpp"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <stdexcept>
#include <string_view>

namespace tpgx::render {
namespace {

// One context for the process: creating it loads the plugin configuration, and Graphviz's
// globals would not tolerate two contexts in use at once anyway.
GVC_t* context() {
  static GVC_t* gvc = gvContext();
  return gvc;
}

int append_to_string(void* chan, const char* text) {
  static_cast<std::string*>(chan)->append(text);
  return 1;
}
int gvc_flush_nothing(void*) { return 0; }

void set_graph(Agraph_t* g, const char* name, const char* value) {
  agsafeset(g, const_cast<char*>(name), const_cast<char*>(value), const_cast<char*>(""));
}

}  // namespace

GraphLayout choose_graph_layout(std::size_t teams, std::size_t edges, std::size_t threshold_teams) {
  GraphLayout layout;
  if (teams > threshold_teams) {
    layout.tier = LayoutTier::kLarge;
    layout.edge_labels = false;
  } else if (edges > kBoundedEdges) {
    layout.tier = LayoutTier::kBounded;
  }
  return layout;
}

void apply_graph_layout(Agraph_t* g, const GraphLayout& layout) {
  set_graph(g, "rankdir", "TB");
  set_graph(g, "outputorder", "edgesfirst");
  set_graph(g, "nodesep", layout.tier == LayoutTier::kLarge ? "0.15" : "0.3");
  set_graph(g, "ranksep", "0.6");
  if (layout.tier == LayoutTier::kDefault) return;
  // Measured on random 100..400-team graphs: network simplex (x positions, with one virtual node
  // per rank an edge or label spans), mincross and spline routing are what grow superlinearly.
  const bool large = layout.tier == LayoutTier::kLarge;
  set_graph(g, "nslimit", "0.2");
  set_graph(g, "nslimit1", "0.2");
  set_graph(g, "mclimit", large ? "0.1" : "0.3");
  set_graph(g, "remincross", "false");
  if (large)
    set_graph(g, "splines", "line");  // spline routing around 28k virtual nodes: half the time
}

std::string graph_to_dot_text(Agraph_t* g) {
  std::string text;
  Agiodisc_t io = *g->clos->disc.io;
  io.putstr = append_to_string;
  io.flush = gvc_flush_nothing;
  Agiodisc_t* saved = g->clos->disc.io;
  g->clos->disc.io = &io;
  const int status = agwrite(g, &text);
  g->clos->disc.io = saved;
  if (status != 0) throw std::runtime_error("Graphviz could not write the DOT text");
  return text;
}

std::string layout_and_render(Agraph_t* g, const GraphLayout& layout, const char* format) {
  GVC_t* gvc = context();
  // Bitmaps are capped (80 in at 96 dpi: 7680 pixels a side); vector output keeps its size.
  set_graph(g, "size", std::string_view(format) == "png" ? "80,80" : "");
  if (gvLayout(gvc, g, layout.engine) != 0)
    throw std::runtime_error(std::string("Graphviz layout '") + layout.engine + "' failed");
  char* data = nullptr;
  unsigned int length = 0;
  const int status = gvRenderData(gvc, g, format, &data, &length);
  std::string out;
  if (status == 0 && data) out.assign(data, length);
  if (data) gvFreeRenderData(data);
  gvFreeLayout(gvc, g);
  if (status != 0) throw std::runtime_error(std::string("Graphviz could not render ") + format);
  return out;
}

}  // namespace tpgx::render
