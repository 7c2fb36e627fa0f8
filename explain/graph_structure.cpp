#include "explain/graph_structure.hpp"

#include <algorithm>
#include <iterator>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/dominator_tree.hpp>
#include <boost/graph/topological_sort.hpp>

namespace tpgx::explain {
namespace {

// Vertices: teams [0, T), action vertices [T, T + A), then one sink every action leads to, so
// that "on every path to an action" is "dominates the sink".
using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS>;
using Vertex = boost::graph_traits<Graph>::vertex_descriptor;

struct Layout {
  std::size_t teams, actions;
  std::size_t of(tpg::VertexRef v) const { return v.is_team() ? v.index : teams + v.index; }
  std::size_t sink() const { return teams + actions; }
};

Graph build_graph(const tpg::Agent& agent, const Layout& layout) {
  Graph g(layout.sink() + 1);
  for (std::size_t t = 0; t < agent.teams.size(); ++t)
    for (const tpg::Edge& e : agent.teams[t].edges) boost::add_edge(t, layout.of(e.destination), g);
  for (std::size_t a = 0; a < layout.actions; ++a)
    boost::add_edge(layout.teams + a, layout.sink(), g);
  return g;
}

}  // namespace

GraphStructure analyse_structure(const tpg::Agent& agent, tpg::VertexRef root) {
  const Layout layout{agent.teams.size(), agent.actions.size()};
  const Graph g = build_graph(agent, layout);
  const std::size_t n = boost::num_vertices(g);
  const Vertex start = layout.of(root);

  GraphStructure s;
  s.reachable.assign(layout.teams, 0);
  s.depth.assign(layout.teams, kUnreachable);
  s.immediate_dominator.assign(layout.teams, kUnreachable);

  std::vector<char> seen(n, 0);
  struct Discover : boost::default_bfs_visitor {
    std::vector<char>* seen;
    void discover_vertex(Vertex v, const Graph&) const { (*seen)[v] = 1; }
  } visitor;
  visitor.seen = &seen;
  boost::breadth_first_search(g, start, boost::visitor(visitor));
  for (std::size_t t = 0; t < layout.teams; ++t) {
    s.reachable[t] = seen[t];
    if (!seen[t]) s.unreachable_teams.push_back(static_cast<std::uint32_t>(t));
  }
  if (!root.is_team()) return s;

  // Longest path from the root, in topological order (topological_sort lists sinks first).
  std::vector<Vertex> order;
  boost::topological_sort(g, std::back_inserter(order));
  std::reverse(order.begin(), order.end());
  s.depth[root.index] = 0;
  for (Vertex v : order) {
    if (v >= layout.teams || s.depth[v] == kUnreachable) continue;
    for (auto [e, end] = boost::out_edges(v, g); e != end; ++e) {
      const Vertex w = boost::target(*e, g);
      if (w < layout.teams) s.depth[w] = std::max(s.depth[w], s.depth[v] + 1);
    }
  }
  for (int d : s.depth) s.max_team_depth = std::max(s.max_team_depth, d + 1);

  // Lengauer-Tarjan needs every vertex reachable from the entry: run it on the reachable part.
  std::vector<std::size_t> compact(n, SIZE_MAX), original;
  for (std::size_t v = 0; v < n; ++v)
    if (seen[v]) {
      compact[v] = original.size();
      original.push_back(v);
    }
  Graph reached(original.size());
  for (std::size_t v : original)
    for (auto [e, end] = boost::out_edges(v, g); e != end; ++e)
      boost::add_edge(compact[v], compact[boost::target(*e, g)], reached);
  const Vertex none = boost::graph_traits<Graph>::null_vertex();
  std::vector<Vertex> idom(original.size(), none);
  boost::lengauer_tarjan_dominator_tree(
      reached, compact[start],
      boost::make_iterator_property_map(idom.begin(), boost::get(boost::vertex_index, reached)));
  for (std::size_t t = 0; t < layout.teams; ++t)
    if (seen[t] && t != start && idom[compact[t]] != none)
      s.immediate_dominator[t] = static_cast<int>(original[idom[compact[t]]]);
  // The dominators of the sink, walked up to the root.
  if (!seen[layout.sink()]) return s;  // no action reachable (not a valid agent)
  for (Vertex v = idom[compact[layout.sink()]]; v != none; v = idom[v]) {
    if (original[v] < layout.teams)
      s.dominator_teams.push_back(static_cast<std::uint32_t>(original[v]));
    if (original[v] == start) break;
  }
  std::reverse(s.dominator_teams.begin(), s.dominator_teams.end());
  return s;
}

}  // namespace tpgx::explain
