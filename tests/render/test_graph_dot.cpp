// Graph pictures: the DOT parses back with the expected nodes and edges, SVG is deterministic and
// carries stable ids, a highlighted path marks exactly its edges, usage styles the edges, PNG is a
// real image.
#include <graphviz/cgraph.h>
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>

#include "core/tpg/gegelati_dot.hpp"
#include "render/graph_dot.hpp"
#include "render/graph_layout.hpp"
#include "render/png_writer.hpp"
#include "tests/common/fixtures.hpp"
#include "testkit/render_agents.hpp"

namespace tpgx::render {
namespace {

using testkit::small_agent;

struct Counts {
  int nodes = 0, edges = 0;
};

Counts parse_counts(const std::string& dot) {
  std::lock_guard<std::mutex> lock(graphviz_mutex());
  Agraph_t* g = agmemread(dot.c_str());
  if (!g) return {-1, -1};
  const Counts c{agnnodes(g), agnedges(g)};
  agclose(g);
  return c;
}

// id -> class of every SVG group with an id of the given prefix ("team-", "edge-", "action-").
std::map<std::string, std::string> svg_groups(const std::string& escaped,
                                              const std::string& prefix) {
  const std::string svg =
      std::regex_replace(escaped, std::regex("&#45;"), "-");  // as the DOM reads it
  std::map<std::string, std::string> out;
  const std::regex group("<g id=\"(" + prefix + "[0-9-]+)\" class=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), group); it != std::sregex_iterator();
       ++it)
    out[(*it)[1]] = (*it)[2];
  return out;
}

GraphPictureOptions all_of_it() {
  GraphPictureOptions o;
  o.subgraph = GraphSubgraph::kAll;
  return o;
}

TEST(GraphDot, AllOfSmallAgentParsesBack) {
  const Counts c = parse_counts(render_graph(small_agent(), all_of_it(), GraphFormat::kDot));
  EXPECT_EQ(c.nodes, 8);  // 4 teams, 4 actions: one node per action vertex, not per edge
  EXPECT_EQ(c.edges, 9);
}

TEST(GraphDot, ReachableFromFirstRootByDefault) {
  const tpg::Agent agent = small_agent();
  const Counts c = parse_counts(render_graph(agent, {}, GraphFormat::kDot));
  EXPECT_EQ(c.nodes, 7);  // T0, T1, T2 and the four actions
  EXPECT_EQ(c.edges, 7);
  GraphPictureOptions second;
  second.root = 1;  // T3: T3, T1, T2 and all four actions
  const Counts d = parse_counts(render_graph(agent, second, GraphFormat::kDot));
  EXPECT_EQ(d.nodes, 7);
  EXPECT_EQ(d.edges, 7);
}

TEST(GraphDot, LabelsSummariseProgramsAndActions) {
  const std::string dot = render_graph(small_agent(), all_of_it(), GraphFormat::kDot);
  EXPECT_NE(dot.find("P4 · 7 lines · b40-b43,b50,b60,b70"), std::string::npos) << dot;
  EXPECT_NE(dot.find("P2 · 3 lines · b5-b7"), std::string::npos);
  EXPECT_NE(dot.find("P3 · 0 lines\""), std::string::npos);
  EXPECT_NE(dot.find("fwd 0.1 m/s"), std::string::npos);
  EXPECT_NE(dot.find("T0\\nroot"), std::string::npos);
}

TEST(GraphDot, LongBeamListsEndInACount) {
  tpg::Agent agent = small_agent();
  agent.programs[0] = testkit::program_reading({1, 3, 5, 7, 9, 11});
  EXPECT_EQ(program_summary(agent, 0), "P0 · 6 lines · b1,b3,b5,b7,+2");
}

TEST(GraphDot, SvgIsDeterministicWithStableIds) {
  const tpg::Agent agent = small_agent();
  const std::string a = render_graph(agent, all_of_it(), GraphFormat::kSvg);
  const std::string b = render_graph(agent, all_of_it(), GraphFormat::kSvg);
  ASSERT_EQ(a, b);
  const auto teams = svg_groups(a, "team-"), edges = svg_groups(a, "edge-"),
             actions = svg_groups(a, "action-");
  EXPECT_EQ(teams.size(), 4u);
  EXPECT_EQ(actions.size(), 4u);
  ASSERT_EQ(edges.size(), 9u);
  EXPECT_NE(teams.at("team-0").find("root"), std::string::npos);
  EXPECT_EQ(teams.at("team-1").find("root"), std::string::npos);
  EXPECT_NE(edges.at("edge-1-2").find("program-4"), std::string::npos);
  EXPECT_NE(actions.at("action-3").find("action-id-30"), std::string::npos);
}

TEST(GraphDot, HighlightMarksExactlyThePath) {
  GraphPictureOptions o = all_of_it();
  o.highlight = GraphHighlight{{0, 1, 2}, {{0, 0}, {1, 2}, {2, 1}}};  // T0 -> T1 -> T2 -> A3
  const std::string svg = render_graph(small_agent(), o, GraphFormat::kSvg);
  std::set<std::string> on_path;
  for (const auto& [id, cls] : svg_groups(svg, "edge-"))
    if (cls.find("on-path") != std::string::npos) on_path.insert(id);
  EXPECT_EQ(on_path, (std::set<std::string>{"edge-0-0", "edge-1-2", "edge-2-1"}));
  std::set<std::string> teams;
  for (const auto& [id, cls] : svg_groups(svg, "team-"))
    if (cls.find("on-path") != std::string::npos) teams.insert(id);
  EXPECT_EQ(teams, (std::set<std::string>{"team-0", "team-1", "team-2"}));
  std::set<std::string> actions;
  for (const auto& [id, cls] : svg_groups(svg, "action-"))
    if (cls.find("on-path") != std::string::npos) actions.insert(id);
  EXPECT_EQ(actions, (std::set<std::string>{"action-3"}));
}

GraphUsage small_usage() {
  // T0 e0 won 90 times, e1 10; T1 e0 40, e1 0, e2 50; T2 e0 0, e1 50; T3 never visited.
  return GraphUsage{{{90, 10}, {40, 0, 50}, {0, 50}, {0, 0}}};
}

TEST(GraphDot, UsageDashesNeverWinningEdgesAndWidensBusyOnes) {
  GraphPictureOptions o = all_of_it();
  o.usage = small_usage();
  const std::string svg = render_graph(small_agent(), o, GraphFormat::kSvg);
  std::set<std::string> never;
  for (const auto& [id, cls] : svg_groups(svg, "edge-"))
    if (cls.find("never-won") != std::string::npos) never.insert(id);
  EXPECT_EQ(never, (std::set<std::string>{"edge-1-1", "edge-2-0", "edge-3-0", "edge-3-1"}));
  const std::string dot = render_graph(small_agent(), o, GraphFormat::kDot);
  EXPECT_NE(dot.find("90 wins"), std::string::npos);
  EXPECT_NE(dot.find("100 visits"), std::string::npos);
  EXPECT_NE(dot.find("penwidth=5.00"), std::string::npos);  // the busiest edge
  EXPECT_NE(dot.find("dashed"), std::string::npos);
}

TEST(GraphDot, VisitedSubgraphKeepsWinningEdges) {
  GraphPictureOptions o;
  o.subgraph = GraphSubgraph::kVisited;
  o.usage = small_usage();
  const Counts c = parse_counts(render_graph(small_agent(), o, GraphFormat::kDot));
  EXPECT_EQ(c.edges, 5);
  EXPECT_EQ(c.nodes, 6);  // T0-T2, A0, A1, A3 (A2 only through a never-won edge)
  o.usage.reset();
  o.highlight = GraphHighlight{{0, 1, 2}, {{0, 0}, {1, 2}, {2, 1}}};
  const Counts p = parse_counts(render_graph(small_agent(), o, GraphFormat::kDot));
  EXPECT_EQ(p.edges, 3);
  EXPECT_EQ(p.nodes, 4);
}

TEST(GraphDot, RejectsWhatDoesNotFit) {
  const tpg::Agent agent = small_agent();
  GraphPictureOptions o;
  o.root = 2;
  EXPECT_THROW(render_graph(agent, o, GraphFormat::kDot), std::invalid_argument);
  o = {};
  o.subgraph = GraphSubgraph::kVisited;
  EXPECT_THROW(render_graph(agent, o, GraphFormat::kDot), std::invalid_argument);
  o = {};
  o.usage = GraphUsage{{{1, 2}}};
  EXPECT_THROW(render_graph(agent, o, GraphFormat::kDot), std::invalid_argument);
  o = {};
  o.highlight = GraphHighlight{{0}, {{0, 5}}};
  EXPECT_THROW(render_graph(agent, o, GraphFormat::kDot), std::invalid_argument);
  EXPECT_THROW(graph_format_from_path("x.jpg"), std::invalid_argument);
  EXPECT_THROW(parse_graph_subgraph("some"), std::invalid_argument);
}

TEST(GraphDot, PngIsARealImage) {
  const std::string png = render_graph(small_agent(), all_of_it(), GraphFormat::kPng);
  const Image image = decode_png(png, "graph.png");
  EXPECT_GT(image.width, 100);
  EXPECT_GT(image.height, 100);
}

TEST(GraphDot, LargeGraphsSwitchToScalableSettings) {
  EXPECT_EQ(choose_graph_layout(150, 200, 150).tier, LayoutTier::kDefault);
  EXPECT_EQ(choose_graph_layout(150, 201, 150).tier, LayoutTier::kBounded);
  EXPECT_TRUE(choose_graph_layout(150, 201, 150).edge_labels);
  EXPECT_EQ(choose_graph_layout(151, 10, 150).tier, LayoutTier::kLarge);
  EXPECT_FALSE(choose_graph_layout(151, 10, 150).edge_labels);
  GraphPictureOptions o;
  o.large_graph_teams = 5;
  const tpg::Agent agent = testkit::synthetic_agent(12, 1);
  const std::string dot = render_graph(agent, o, GraphFormat::kDot);
  EXPECT_NE(dot.find("nslimit"), std::string::npos);
  EXPECT_NE(dot.find("tooltip"), std::string::npos);  // summaries move to tooltips
  const std::string svg = render_graph(agent, o, GraphFormat::kSvg);
  EXPECT_EQ(svg_groups(svg, "team-").size(), 12u);
}

TEST(GraphDot, FixtureFullGraphCounts) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const tpg::Agent agent =
      tpg::import_gegelati_dot(tpgx::testing::gegelati_fixture_dir() / "gegelati_full.dot");
  ASSERT_EQ(agent.teams.size(), 42u);
  std::size_t edges = 0;
  for (const auto& t : agent.teams) edges += t.edges.size();
  ASSERT_EQ(edges, 194u);
  const Counts all = parse_counts(render_graph(agent, all_of_it(), GraphFormat::kDot));
  EXPECT_EQ(all.nodes, static_cast<int>(42 + agent.actions.size()));
  EXPECT_EQ(all.edges, 194);
  for (std::size_t r = 0; r < agent.roots.size(); r += 7) {
    const tpg::Agent policy = tpg::extract_policy(agent, agent.roots[r]);
    std::size_t policy_edges = 0;
    for (const auto& t : policy.teams) policy_edges += t.edges.size();
    GraphPictureOptions o;
    o.root = r;
    const Counts c = parse_counts(render_graph(agent, o, GraphFormat::kDot));
    EXPECT_EQ(c.nodes, static_cast<int>(policy.teams.size() + policy.actions.size()))
        << "root " << r;
    EXPECT_EQ(c.edges, static_cast<int>(policy_edges)) << "root " << r;
  }
  const std::string a = render_graph(agent, all_of_it(), GraphFormat::kSvg);
  EXPECT_EQ(a, render_graph(agent, all_of_it(), GraphFormat::kSvg));
  EXPECT_EQ(svg_groups(a, "edge-").size(), 194u);
}

}  // namespace
}  // namespace tpgx::render
