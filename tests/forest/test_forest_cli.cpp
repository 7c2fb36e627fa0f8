// The built tpg-explain binary: `forest` and `bench sim`, their output and their errors.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/forest/forest.hpp"
#include "tests/forest/forest_testing.hpp"

namespace tpgx::forest {
namespace {

namespace fs = std::filesystem;

struct CliResult {
  int status;
  std::string out, err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A path as one shell word (streamed: GCC 12 warns falsely on string concatenation here).
std::string quoted(const fs::path& p) {
  std::ostringstream s;
  s << '\'' << p.string() << '\'';
  return s.str();
}

// Runs tpg-explain with `args` (shell words), capturing both streams in files named after the
// process (CTest runs the tests of this program in parallel).
CliResult cli(const std::string& args) {
  const fs::path dir = fs::temp_directory_path();
  const std::string stem = "tpgx_forest_cli_" + std::to_string(getpid());
  const fs::path out = dir / (stem + ".out"), err = dir / (stem + ".err");
  const std::string command =
      quoted(TPGX_CLI_PATH) + " " + args + " >" + quoted(out) + " 2>" + quoted(err);
  const int raw = std::system(command.c_str());
  CliResult run{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
  fs::remove(out);
  fs::remove(err);
  return run;
}

fs::path write_temp(const char* name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / (std::to_string(getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path;
}

TEST(ForestCli, JsonListsTheSeedsForest) {
  const fs::path env = forest_test::example_env("dynamic.json");
  const CliResult run = cli("forest --env " + quoted(env) + " --seed 7 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j.at("version"), 1);
  EXPECT_EQ(j.at("seed"), 7);
  EXPECT_EQ(j.at("env"), forest_config_to_json(forest_test::dynamic()));
  const auto expected = generate_forest(forest_test::dynamic(), 7);
  ASSERT_EQ(j.at("trees").size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& t = j.at("trees")[i];
    const Tree got{t.at("x").get<double>(), t.at("y").get<double>(), t.at("r").get<double>(),
                   t.at("vx").get<double>()};
    EXPECT_EQ(got, expected[i]) << i;
  }
}

TEST(ForestCli, TextIsATableWithACount) {
  const CliResult run =
      cli("forest --env " + quoted(forest_test::example_env("static100.json")) + " --seed 3");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto n = generate_forest(forest_test::static100(), 3).size();
  EXPECT_NE(run.out.find("trees: " + std::to_string(n)), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("vx"), std::string::npos);
}

TEST(ForestCli, BadConfigIsExitTwoNamingFileAndField) {
  const fs::path bad = write_temp("tpgx_forest_cli_bad.json", R"({"n_trees": "many"})");
  CliResult run = cli("forest --env " + quoted(bad) + " --seed 1 --json");
  EXPECT_EQ(run.status, 2);
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_NE(run.err.find(bad.string()), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("n_trees"), std::string::npos) << run.err;

  const fs::path unknown = write_temp("tpgx_forest_cli_unknown.json", R"({"lidar_rang": 3})");
  run = cli("bench sim --env " + quoted(unknown) + " --seconds 0.1");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("lidar_rang"), std::string::npos) << run.err;
  fs::remove(bad);
  fs::remove(unknown);

  run = cli("forest --env /nonexistent/env.json --seed 1");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("/nonexistent/env.json"), std::string::npos) << run.err;
  EXPECT_EQ(cli("forest --seed 1").status, 2);  // --env is required
}

TEST(ForestCli, HelpOnEveryCommand) {
  for (const char* command : {"forest --help", "bench --help", "bench sim --help"}) {
    const CliResult run = cli(command);
    EXPECT_EQ(run.status, 0) << command;
    EXPECT_NE(run.out.find("--"), std::string::npos) << command;
  }
}

TEST(ForestCli, BenchSimEndsWithStepsPerSecond) {
  const CliResult run = cli("bench sim --env " + quoted(forest_test::example_env("static50.json")) +
                            " --seconds 0.2 --seed 5");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto last_start = run.out.rfind('\n', run.out.size() - 2);
  const std::string last = run.out.substr(last_start == std::string::npos ? 0 : last_start + 1);
  ASSERT_EQ(last.rfind("steps_per_second: ", 0), 0u) << run.out;
  const std::string number = last.substr(18, last.size() - 19);
  EXPECT_FALSE(number.empty());
  EXPECT_EQ(number.find_first_not_of("0123456789"), std::string::npos) << last;
  EXPECT_GT(std::stoll(number), 1000);
}

}  // namespace
}  // namespace tpgx::forest
