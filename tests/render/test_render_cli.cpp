// The dot and render commands, run through the built tpg-explain on a trace and stats it records.
#include <graphviz/cgraph.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include "core/tpg/agent_file.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "render/graph_layout.hpp"
#include "render/png_writer.hpp"
#include "testkit/render_agents.hpp"

namespace tpgx::render {
namespace {

namespace fs = std::filesystem;

// Appended, not "'" + ...: GCC 12 misreports that form (-Wrestrict, GCC bug 105329).
std::string quoted(const fs::path& p) {
  return std::string(1, '\'').append(p.string()).append(1, '\'');
}

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / ("tpgx_render_cli_" + test);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    agent_ = dir_ / "agent.json";
    trace_ = dir_ / "trace.json";
    stats_ = dir_ / "stats.json";
    tpg::save_agent(testkit::small_agent(), agent_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The exit status; stderr is kept in err_.
  int run(const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    const std::string command = quoted(TPGX_CLI_PATH) + " " + args + " >/dev/null 2>" + quoted(err);
    const int raw = std::system(command.c_str());
    err_ = read_file(err);
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  void record_trace_and_stats() {
    const fs::path env = fs::path(TPGX_SOURCE_DIR) / "examples" / "envs" / "static50.json";
    ASSERT_EQ(
        run("trace " + quoted(agent_) + " --env " + quoted(env) + " --seed 2 -o " + quoted(trace_)),
        0)
        << err_;
    ASSERT_EQ(run("stats " + quoted(agent_) + " --env " + quoted(env) + " --seeds 0..4 -o " +
                  quoted(stats_)),
              0)
        << err_;
  }
  fs::path path(const char* name) const { return dir_ / name; }

  fs::path dir_, agent_, trace_, stats_;
  std::string err_;
};

std::size_t count_matches(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  return static_cast<std::size_t>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

TEST_F(RenderCli, DotWritesEveryFormatByExtension) {
  ASSERT_EQ(run("dot " + quoted(agent_) + " -o " + quoted(path("g.dot")) + " --subgraph all"), 0)
      << err_;
  {
    std::lock_guard<std::mutex> lock(graphviz_mutex());
    Agraph_t* g = agmemread(read_file(path("g.dot")).c_str());
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(agnnodes(g), 8);
    EXPECT_EQ(agnedges(g), 9);
    agclose(g);
  }
  ASSERT_EQ(run("dot " + quoted(agent_) + " -o " + quoted(path("g.svg"))), 0) << err_;
  EXPECT_NE(read_file(path("g.svg")).find("<svg"), std::string::npos);
  ASSERT_EQ(run("dot " + quoted(agent_) + " -o " + quoted(path("g.png")) + " --root 1"), 0) << err_;
  EXPECT_GT(decode_png(read_file(path("g.png")), "g.png").width, 100);
}

TEST_F(RenderCli, DotRejectsBadInputWithStatus2) {
  EXPECT_EQ(run("dot " + quoted(agent_) + " -o " + quoted(path("g.jpg"))), 2);
  EXPECT_NE(err_.find(".jpg"), std::string::npos);
  EXPECT_EQ(run("dot " + quoted(agent_) + " -o " + quoted(path("g.svg")) +
                " --subgraph reachable --root 5"),
            2);
  EXPECT_NE(err_.find("root 5"), std::string::npos);
  EXPECT_EQ(run("dot " + quoted(agent_) + " -o " + quoted(path("g.svg")) + " --subgraph nearby"),
            2);
  EXPECT_FALSE(fs::exists(path("g.svg")));
}

TEST_F(RenderCli, DotDrawsATracedPathAndUsage) {
  record_trace_and_stats();
  const nlohmann::json trace = load_json_file(trace_);
  const std::size_t path_length = trace["steps"][0]["path"].size();
  ASSERT_GT(path_length, 0u);
  ASSERT_EQ(run("dot " + quoted(agent_) + " -o " + quoted(path("step.svg")) + " --trace " +
                quoted(trace_) + " --step 0"),
            0)
      << err_;
  const std::string svg = read_file(path("step.svg"));
  EXPECT_EQ(count_matches(svg, "class=\"edge [^\"]*on&#45;path"), path_length);
  EXPECT_EQ(count_matches(svg, "class=\"node team[^\"]*on&#45;path"), path_length);
  ASSERT_EQ(run("dot " + quoted(agent_) + " -o " + quoted(path("usage.dot")) + " --stats " +
                quoted(stats_) + " --subgraph visited"),
            0)
      << err_;
  EXPECT_NE(read_file(path("usage.dot")).find(" wins"), std::string::npos);
  ASSERT_EQ(run("dot " + quoted(agent_) + " -o " + quoted(path("episode.dot")) + " --trace " +
                quoted(trace_)),
            0)
      << err_;
  EXPECT_NE(read_file(path("episode.dot")).find(" visits"), std::string::npos);
  EXPECT_EQ(run("dot " + quoted(agent_) + " -o " + quoted(path("x.svg")) + " --trace " +
                quoted(trace_) + " --step 99999"),
            2);
}

TEST_F(RenderCli, RenderWritesAnImageAndFrames) {
  record_trace_and_stats();
  const std::size_t steps = load_json_file(trace_)["steps"].size();
  ASSERT_EQ(run("render " + quoted(trace_) + " -o " + quoted(path("t.png")) + " --step 0"), 0)
      << err_;
  const Image image = decode_png(read_file(path("t.png")), "t.png");
  EXPECT_EQ(image.width, 840);
  EXPECT_EQ(image.height, 1080);
  ASSERT_EQ(
      run("render " + quoted(trace_) + " --frames " + quoted(path("frames")) + " --size 120x160"),
      0)
      << err_;
  std::size_t frames = 0;
  for (const auto& entry : fs::directory_iterator(path("frames"))) {
    (void)entry;
    ++frames;
  }
  EXPECT_EQ(frames, steps + 1);
  EXPECT_EQ(decode_png(read_file(path("frames") / "frame_00000.png"), "frame").width, 120);
  EXPECT_EQ(run("render " + quoted(trace_) + " -o " + quoted(path("u.png")) + " --size 12x5000"),
            2);
  EXPECT_EQ(run("render " + quoted(trace_)), 2);
  EXPECT_EQ(run("render " + quoted(agent_) + " -o " + quoted(path("v.png"))), 2);  // not a trace
}

}  // namespace
}  // namespace tpgx::render
