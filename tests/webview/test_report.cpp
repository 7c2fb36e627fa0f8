// The report's C++ side: script-safe JSON, the embedded data against the trace, the directory.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "core/forest/config.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/csv.hpp"
#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"
#include "explain/episode.hpp"
#include "explain/ppo_trace.hpp"
#include "explain/robustness.hpp"
#include "testkit/synthetic_agent.hpp"
#include "explain/trace.hpp"
#include "tests/common/fixtures.hpp"
#include "webview/base64.hpp"
#include "webview/report.hpp"
#include "webview/report_data.hpp"
#include "webview/report_page.hpp"

namespace {

using namespace tpgx;
using nlohmann::json;
using webview::base64_decode;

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

std::vector<double> unpacked_doubles(const json& text) {
  const std::string bytes = base64_decode(text.get<std::string>());
  std::vector<double> out(bytes.size() / sizeof(double));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(double));
  return out;
}

bool same_bits(double a, double b) {
  return std::isnan(a) ? std::isnan(b) : a == b && std::signbit(a) == std::signbit(b);
}

template <class T>
std::vector<T> unpacked(const json& text) {
  const std::string bytes = base64_decode(text.get<std::string>());
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

// Every bid and read value of the page's data, decoded as report.js decodes it, is the trace's
// double, bit for bit; the paths, the edges of each team and the read beams are the trace's.
void expect_data_matches_trace(const json& data, const explain::EpisodeTrace& trace) {
  const json& steps = data["steps"];
  ASSERT_EQ(steps["count"], trace.steps.size());
  const std::vector<double> values = unpacked_doubles(steps["bid_values"]);
  std::vector<std::uint32_t> index;
  if (steps["bid_index_bytes"] == 2) {
    for (std::uint16_t i : unpacked<std::uint16_t>(steps["bid_index"])) index.push_back(i);
  } else {
    index = unpacked<std::uint32_t>(steps["bid_index"]);
  }
  const std::string ones = base64_decode(steps["read_ones"].get<std::string>());
  const std::vector<double> reads = unpacked_doubles(steps["reads"]);
  std::size_t next_index = 0, read = 0, value = 0;
  for (std::size_t k = 0; k < trace.steps.size(); ++k) {
    ASSERT_EQ(steps["vertex"][k], trace.steps[k].action_vertex) << "step " << k;
    const auto path = trace.path(k);
    const json& page_path = steps["paths"][k];
    ASSERT_EQ(page_path.size(), 2 * path.size()) << "step " << k;
    std::set<std::uint16_t> beams;
    std::map<std::uint32_t, double> bid_of;
    for (std::size_t v = 0; v < path.size(); ++v) {
      ASSERT_EQ(page_path[2 * v], path[v].team);
      ASSERT_EQ(page_path[2 * v + 1], path[v].winner);
      const json& edges = data["teams"][std::to_string(path[v].team)];
      const auto trace_edges = trace.edges(path[v]);
      ASSERT_EQ(edges.size(), trace_edges.size());
      for (std::size_t e = 0; e < trace_edges.size(); ++e) {
        ASSERT_EQ(edges[e][0], trace_edges[e].program);
        ASSERT_EQ(edges[e][1], explain::vertex_name(trace_edges[e].destination));
        const json& program = data["programs"][std::to_string(trace_edges[e].program)];
        double bid = 0;
        if (!program[3].is_null()) {
          bid = JsonReader(program[3], "constant").number();
        } else if (bid_of.count(trace_edges[e].program)) {
          bid = bid_of[trace_edges[e].program];
        } else {
          ASSERT_LT(next_index, index.size());
          ASSERT_LT(index[next_index], values.size());
          bid = bid_of[trace_edges[e].program] = values[index[next_index++]];
        }
        ASSERT_TRUE(same_bits(bid, trace_edges[e].raw_bid)) << "step " << k << " edge " << e;
        for (std::uint16_t b : program[1]) beams.insert(b);
      }
    }
    const auto trace_beams = trace.read_beams(k);
    ASSERT_EQ(std::vector<std::uint16_t>(beams.begin(), beams.end()), trace_beams) << "step " << k;
    for (std::uint16_t b : trace_beams) {
      const bool one = (static_cast<unsigned char>(ones[read / 8]) >> (read % 8)) & 1;
      ++read;
      const double page = one ? 1.0 : reads.at(value++);
      ASSERT_TRUE(same_bits(page, trace.observation(k)[b])) << "step " << k << " beam " << b;
    }
  }
  EXPECT_EQ(next_index, index.size());
  EXPECT_EQ(value, reads.size());
}

TEST(BuildReport, DataEqualsTheTraceOfTheCautiousAgent) {
  const tpg::Agent agent = testkit::make_cautious_agent();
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
  EXPECT_EQ(data["version"], 2);
  EXPECT_EQ(data["kind"], "tpg");
  EXPECT_EQ(data["stats"]["episodes"], 1);  // default: the episode's own seed
  EXPECT_EQ(data["attribution"]["steps"].size(), report.explained_steps);
  EXPECT_EQ(data["answers"].size(), report.explained_steps);
  EXPECT_LE(report.explained_steps, 9u);
  EXPECT_GT(report.explained_steps, 0u);
  EXPECT_EQ(data["graph"]["default"].get<std::string>().rfind("<svg", 0), 0u);
  EXPECT_EQ(data["graph"]["whole"].get<std::string>().rfind("<svg", 0), 0u);
  EXPECT_LE(data["graph"]["default_teams"], data["graph"]["whole_teams"]);
  EXPECT_TRUE(data["importance"]["svg"].is_string());
  EXPECT_TRUE(data["ppo"].is_null());
  EXPECT_EQ(file_of(report, "trajectory.png").substr(1, 3), "PNG");
  EXPECT_EQ(data["image"]["width"].get<int>() > 0, true);
}

TEST(BuildReport, HostileStringsNeverAppearAsMarkup) {
  tpg::Agent agent = testkit::make_random_agent(7);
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
  options.replace_foreign = true;  // stale.txt is no report's file: replacing it needs --force
  const webview::ReportFiles report =
      webview::write_report(testkit::make_random_agent(3), static50(), options, dir);
  for (const char* name : {"index.html", "report.js", "report.css", "graph.svg", "graph-whole.svg",
                           "importance.svg", "trajectory.png"})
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
  EXPECT_THROW(webview::build_report(testkit::make_random_agent(3), static50(), options),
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

// Every answer paragraph is the one explain/ writes for that step.
TEST(BuildReport, AnswersAreExplainsParagraphs) {
  const tpg::Agent agent = testkit::make_random_agent(11);
  webview::ReportOptions options;
  options.seed = 2;
  options.explained_steps_cap = 6;
  const webview::ReportFiles report = webview::build_report(agent, static50(), options);
  const json data = embedded_data(file_of(report, "index.html"));
  const explain::EpisodeTrace trace = explain::trace_episode(agent, static50(), 2, 0);
  ASSERT_GT(data["answers"].size(), 0u);
  explain::DecisionCertifier certifier(agent, trace);
  for (const json& a : data["answers"]) {
    const std::size_t k = a[0];
    const explain::StepExplanation e = explain::explain_step(&agent, trace, k);
    // With the certified radii (the default), each paragraph ends with its step's radius.
    const double radius = certifier.certify(k).radius;
    EXPECT_EQ(a[1],
              explain::answer_decision(trace, e, explain::trace_input_names(trace), radius).text);
  }
}

// The GEGELATI fixture agent on its own recorded observations (its environment is not the
// forest): one step per row, the engine's decisions, no trajectory or LiDAR, said so.
TEST(BuildObservationReport, GegelatiFixtureRows) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const auto dir = tpgx::testing::gegelati_fixture_dir();
  const tpg::Agent agent = tpg::import_gegelati_dot(dir / "gegelati_best.dot");
  const ObservationTable table = read_observation_csv(dir / "observations.csv");
  webview::ReportOptions options;
  options.explained_steps_cap = 20;
  const webview::ReportFiles report = webview::build_observation_report(agent, table, options);
  const json data = embedded_data(file_of(report, "index.html"));
  EXPECT_EQ(data["source"], "observations");
  EXPECT_TRUE(data["image"].is_null());
  EXPECT_TRUE(data["lidar"].is_null());
  EXPECT_TRUE(data["stats"].is_null());
  ASSERT_FALSE(data["notes"].empty());
  EXPECT_NE(data["notes"][0].get<std::string>().find("left out"), std::string::npos);
  const auto expected = tpgx::testing::read_csv_rows(dir / "expected_best.csv");
  ASSERT_EQ(data["steps"]["count"], expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const std::uint32_t vertex = data["steps"]["vertex"][i];
    EXPECT_EQ(std::to_string(agent.actions[vertex].id), expected[i][2]) << "row " << i;
  }
  expect_data_matches_trace(data, explain::trace_observations(agent, table));
  EXPECT_FALSE(data["answers"].empty());
  for (const auto& [name, content] : report.files) EXPECT_NE(name, "trajectory.png");
}

// A PPO model's episode, and a TPG episode with a PPO model beside it.
TEST(BuildReport, PpoEpisodeAndComparison) {
  ppo::PpoConfig config;
  const forest::ForestConfig env = static50();
  const ppo::PpoModel model(config, env, 5);  // untrained: a short episode
  webview::ReportOptions options;
  options.seed = 4;
  options.ppo_shapley_steps = 3;
  const webview::ReportFiles ppo_report = webview::build_ppo_report(model, env, options);
  const json ppo_data = embedded_data(file_of(ppo_report, "index.html"));
  const explain::EpisodeTrace ppo_trace = explain::trace_ppo_episode(model, env, 4);
  EXPECT_EQ(ppo_data["kind"], "ppo");
  EXPECT_TRUE(ppo_data["graph"].is_null());
  ASSERT_EQ(ppo_data["ppo"]["actions"].size(), ppo_trace.steps.size());
  for (std::size_t k = 0; k < ppo_trace.steps.size(); ++k)
    EXPECT_EQ(ppo_data["ppo"]["actions"][k], ppo_trace.steps[k].action_id);
  EXPECT_EQ(ppo_data["ppo"]["answers"].size(), ppo_trace.steps.size());

  const tpg::Agent agent = testkit::make_cautious_agent();
  options.compare = &model;
  options.compare_origin = "model.json";
  options.explained_steps_cap = 3;
  const webview::ReportFiles report = webview::build_report(agent, env, options);
  const json data = embedded_data(file_of(report, "index.html"));
  const explain::EpisodeTrace trace = explain::trace_episode(agent, env, 4, 0);
  ASSERT_TRUE(data["ppo"]["compare"]);
  ASSERT_EQ(data["ppo"]["actions"].size(), trace.steps.size());
  explain::PpoPolicyProbe probe(model);
  std::size_t agree = 0;
  for (std::size_t k = 0; k < trace.steps.size(); ++k) {
    const int action = probe.greedy_action(trace.observation(k).data());
    EXPECT_EQ(data["ppo"]["actions"][k], action) << "step " << k;
    agree += action == trace.steps[k].action_id;
  }
  EXPECT_EQ(data["ppo"]["agree"], agree);
}

}  // namespace
