// The report's C++ side: script-safe JSON, the embedded data against the trace, the directory.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/forest/config.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "explain/json_values.hpp"
#include "explain/synthetic_agent.hpp"
#include "explain/trace.hpp"
#include "tests/common/fixtures.hpp"
#include "webview/report.hpp"
#include "webview/report_data.hpp"
#include "webview/report_page.hpp"

namespace {

using namespace tpgx;
using nlohmann::json;

const std::string kHostile = "</script><img src=x onerror=alert(1)>";

forest::ForestConfig static50() {
  return forest::load_forest_config(std::filesystem::path(TPGX_SOURCE_DIR) /
                                    "examples/envs/static50.json");
}

// The data embedded in an index.html, parsed back.
json embedded_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"data\">";
  const auto begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const auto end = html.find("</script>", begin);
  return json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

const std::string& file_of(const webview::ReportFiles& report, const std::string& name) {
  for (const auto& [n, content] : report.files)
    if (n == name) return content;
  throw std::runtime_error("no file " + name);
}

// A trace value (number, or "nan" / "inf" / "-inf") against the double it was made from.
bool same_double(const json& value, double expected) {
  if (std::isnan(expected)) return value == "nan";
  return value == explain::json_double<json>(expected);
}

TEST(ScriptSafeJson, NoStringCanCloseTheElement) {
  nlohmann::ordered_json data = {{"label", kHostile}, {"more", "a & b <!-- c --> \xff"}};
  const std::string text = webview::script_safe_json(data);
  EXPECT_EQ(text.find('<'), std::string::npos);
  EXPECT_EQ(text.find('>'), std::string::npos);
  EXPECT_EQ(text.find('&'), std::string::npos);
  const json back = json::parse(text);
  EXPECT_EQ(back["label"], kHostile);
  EXPECT_EQ(back["more"], "a & b <!-- c --> \xEF\xBF\xBD");  // bad UTF-8 becomes U+FFFD
}

TEST(IndexHtml, EmbedsTheDataOnceAndLinksTheAssets) {
  const std::string html = webview::index_html({{"label", kHostile}});
  EXPECT_EQ(html.find(kHostile), std::string::npos);
  EXPECT_EQ(embedded_data(html)["label"], kHostile);
  EXPECT_NE(html.find("<script src=\"report.js\"></script>"), std::string::npos);
  EXPECT_NE(html.find("href=\"report.css\""), std::string::npos);
  EXPECT_EQ(html.find("{{REPORT_DATA}}"), std::string::npos);
  EXPECT_THROW(webview::embedded_asset("missing.js"), std::out_of_range);
}

TEST(ExplainedSteps, EveryStepUpToTheCapElseFragileAndEvenlySpacedOnes) {
  EXPECT_EQ(webview::explained_steps(4, {2}, 4), (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(webview::explained_steps(10, {7, 3, 30}, 3), (std::vector<std::size_t>{0, 3, 4, 7, 9}));
  EXPECT_EQ(webview::explained_steps(5, {}, 1), (std::vector<std::size_t>{0}));
  EXPECT_TRUE(webview::explained_steps(0, {1}, 4).empty());
  EXPECT_TRUE(webview::explained_steps(3, {}, 0).empty());
}

// Every bid, margin and read value of the page's data equals the trace's double.
void expect_data_matches_trace(const json& data, const explain::EpisodeTrace& trace) {
  ASSERT_EQ(data["steps"].size(), trace.steps.size());
  for (std::size_t k = 0; k < trace.steps.size(); ++k) {
    const json& step = data["steps"][k];
    ASSERT_EQ(step[2], trace.steps[k].action_id) << "step " << k;
    ASSERT_EQ(step[3], trace.steps[k].action_vertex) << "step " << k;
    const auto path = trace.path(k);
    ASSERT_EQ(step[4].size(), path.size()) << "step " << k;
    for (std::size_t v = 0; v < path.size(); ++v) {
      const json& visit = step[4][v];
      ASSERT_EQ(visit[0], path[v].team);
      ASSERT_EQ(visit[1], path[v].winner);
      ASSERT_TRUE(same_double(visit[2], path[v].margin)) << "step " << k << " visit " << v;
      const auto edges = trace.edges(path[v]);
      ASSERT_EQ(visit[3].size(), edges.size());
      for (std::size_t e = 0; e < edges.size(); ++e) {
        ASSERT_EQ(visit[3][e][0], edges[e].program);
        ASSERT_TRUE(same_double(visit[3][e][1], edges[e].raw_bid)) << "step " << k << " edge " << e;
        ASSERT_TRUE(same_double(visit[3][e][2], edges[e].ranked_bid))
            << "step " << k << " edge " << e;
      }
    }
    const auto beams = trace.read_beams(k);
    ASSERT_EQ(step[6].size(), beams.size());
    for (std::size_t b = 0; b < beams.size(); ++b) {
      ASSERT_EQ(step[6][b][0], beams[b]);
      ASSERT_TRUE(same_double(step[6][b][1], trace.observation(k)[beams[b]]));
    }
  }
}

TEST(BuildReport, DataEqualsTheTraceOfTheCautiousAgent) {
  const tpg::Agent agent = explain::make_cautious_agent();
  const forest::ForestConfig config = static50();
  webview::ReportOptions options;
  options.seed = 3;
  options.fragile_count = 5;
  options.explained_steps_cap = 4;
  const webview::ReportFiles report = webview::build_report(agent, config, options);
  const explain::EpisodeTrace trace = explain::trace_episode(agent, config, 3, 0);
  EXPECT_EQ(report.steps, trace.steps.size());

  const json data = embedded_data(file_of(report, "index.html"));
  EXPECT_EQ(data["format"], webview::kReportDataFormat);
  EXPECT_EQ(data["summary"]["agent_hash"], trace.agent_hash);
  EXPECT_EQ(data["summary"]["seed"], 3);
  EXPECT_EQ(data["summary"]["outcome"], forest::outcome_name(trace.outcome));
  expect_data_matches_trace(data, trace);
  EXPECT_EQ(data["stats"]["episodes"], 1);  // default: the episode's own seed
  EXPECT_EQ(data["attribution"]["steps"].size(), report.explained_steps);
  EXPECT_LE(report.explained_steps, 9u);
  EXPECT_GT(report.explained_steps, 0u);
  EXPECT_EQ(data["graph_svg"].get<std::string>().rfind("<svg", 0), 0u);
  EXPECT_EQ(file_of(report, "trajectory.png").substr(1, 3), "PNG");
  EXPECT_EQ(data["image"]["width"].get<int>() > 0, true);
}

TEST(BuildReport, HostileStringsNeverAppearAsMarkup) {
  tpg::Agent agent = explain::make_random_agent(7);
  agent.provenance = {{"source", kHostile}};
  for (auto& action : agent.actions) action.label = kHostile;
  webview::ReportOptions options;
  options.explained_steps_cap = 2;
  const webview::ReportFiles report = webview::build_report(agent, static50(), options);
  const std::string& html = file_of(report, "index.html");
  EXPECT_EQ(html.find("<img src=x"), std::string::npos);
  EXPECT_EQ(file_of(report, "graph.svg").find("<img"),
            std::string::npos);  // Graphviz escapes labels
  const json data = embedded_data(html);
  EXPECT_EQ(data["summary"]["provenance"]["source"], kHostile);
  EXPECT_EQ(data["actions"][0][1], kHostile);
}

TEST(WriteReport, WritesTheWholeDirectoryAndReplacesIt) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("tpgx-webview-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "stale.txt", "old");
  webview::ReportOptions options;
  options.explained_steps_cap = 2;
  const webview::ReportFiles report =
      webview::write_report(explain::make_random_agent(3), static50(), options, dir);
  for (const char* name : {"index.html", "report.js", "report.css", "graph.svg", "trajectory.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  EXPECT_FALSE(std::filesystem::exists(dir / "stale.txt"));
  EXPECT_EQ(read_file(dir / "report.js"), webview::embedded_asset("report.js"));
  std::size_t bytes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) bytes += entry.file_size();
  EXPECT_EQ(bytes, report.bytes());
  std::filesystem::remove_all(dir);
}

TEST(BuildReport, RejectsAnUnknownRoot) {
  webview::ReportOptions options;
  options.root = 99;
  EXPECT_THROW(webview::build_report(explain::make_random_agent(3), static50(), options),
               ConfigError);
}

TEST(BuildReport, GegelatiFixtureAgent) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const tpg::Agent agent =
      tpg::import_gegelati_dot(tpgx::testing::gegelati_fixture_dir() / "gegelati_best.dot");
  webview::ReportOptions options;
  options.seed = 1;
  const webview::ReportFiles report = webview::build_report(agent, static50(), options);
  const explain::EpisodeTrace trace = explain::trace_episode(agent, static50(), 1, 0);
  expect_data_matches_trace(embedded_data(file_of(report, "index.html")), trace);
  EXPECT_LT(report.bytes(), 10u << 20);
}

}  // namespace
