// `tpg-explain codegen` through the built program: the files, the report (text and JSON), the
// errors (exit status 2, nothing written), --verify on a CSV and on traced episodes, and the
// written Makefile's replay tool printing exactly what `tpg-explain act` prints.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "core/tpg/agent_file.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/rng.hpp"
#include "testkit/synthetic_agent.hpp"
#include "tests/codegen/codegen_testing.hpp"

namespace tpgx::codegen {
namespace {

namespace fs = std::filesystem;

using codegen_test::build_folder;

ProcessResult cli(std::vector<std::string> args) {
  args.insert(args.begin(), TPGX_CLI_PATH);
  return run_process(args);
}

class CodegenCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = build_folder("work");
    agent_ = dir_ / "agent.json";
    observations_ = dir_ / "obs.csv";
    out_ = dir_ / "lib";
    testkit::RandomAgentOptions o;
    o.teams = 6;
    o.shared_program = 0.4;
    tpg::save_agent(testkit::make_random_agent(77, o), agent_);
    // Observations in [0, 1] (the LiDAR's range, where --prune exact is proven) and a NaN row.
    Rng rng(5);
    std::ofstream csv(observations_);
    for (int i = 0; i < 200; ++i)
      for (int j = 0; j < 72; ++j)
        csv << (i == 7 && j == 3 ? std::string("nan") : format_double(rng.uniform01()))
            << (j == 71 ? "\n" : ",");
  }
  fs::path dir_, agent_, observations_, out_;
};

TEST_F(CodegenCli, HelpNamesTheOptions) {
  const ProcessResult r = cli({"codegen", "--help"});
  EXPECT_EQ(r.exit_status, 0);
  for (const char* option : {"--all-roots", "--path", "--prune", "--verify", "--float", "--name"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

TEST_F(CodegenCli, BadInputIsStatus2AndWritesNothing) {
  EXPECT_EQ(cli({"codegen", (dir_ / "missing.json").string(), "-o", out_.string()}).exit_status, 2);
  const ProcessResult bad_name =
      cli({"codegen", agent_.string(), "-o", out_.string(), "--name", "9lives"});
  EXPECT_EQ(bad_name.exit_status, 2);
  EXPECT_NE(bad_name.err.find("--name"), std::string::npos) << bad_name.err;
  EXPECT_EQ(cli({"codegen", agent_.string(), "-o", out_.string(), "--root", "99"}).exit_status, 2);
  EXPECT_EQ(cli({"codegen", agent_.string(), "-o", out_.string(), "--verify-episodes", "0..1"})
                .exit_status,
            2);  // --env missing
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(CodegenCli, VerifiesOnACsvAndReportsAsJson) {
  TPGX_REQUIRE_HOST_COMPILERS();
  const ProcessResult r =
      cli({"codegen", agent_.string(), "-o", out_.string(), "--all-roots", "--path", "--verify",
           observations_.string(), "--cc", codegen_test::host_compilers()[0], "--json"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["format"], "tpg-explain-codegen-report");
  EXPECT_EQ(doc["version"], 1);
  EXPECT_EQ(doc["verification"]["identical"], true);
  EXPECT_EQ(doc["verification"]["paths_compared"], true);
  EXPECT_EQ(doc["verification"]["decisions"], 200 * tpg::load_agent(agent_).roots.size());
  EXPECT_EQ(doc["prune_exact"]["applied"], false);
  EXPECT_EQ(doc["cortex_m4"].is_null(), !*TPGX_TEST_ARM_GCC);
  for (const char* f : {"tpg.h", "tpg.c", "tpg_replay.c", "Makefile", "README.md"})
    EXPECT_TRUE(fs::exists(out_ / f)) << f;
}

TEST_F(CodegenCli, PrunedOutputCarriesItsAgentAndVerifiesOnEpisodes) {
  TPGX_REQUIRE_HOST_COMPILERS();
  const fs::path env = fs::path(TPGX_SOURCE_DIR) / "examples" / "envs" / "static50.json";
  const ProcessResult r =
      cli({"codegen", agent_.string(), "-o", out_.string(), "--name", "pruned", "--path", "--prune",
           "exact", "--verify-episodes", "0..2", "--env", env.string(), "--arm-gcc", "none"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("identical actions and paths"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the exact tier of prune removed"), std::string::npos) << r.out;
  const tpg::Agent pruned = tpg::load_agent(out_ / "pruned_agent.json");
  EXPECT_NE(read_file(out_ / "pruned.h").find(tpg::agent_hash(pruned)), std::string::npos);
}

// One root, no path: PREFIX_decide alone, from the agent's root 1.
TEST_F(CodegenCli, OneRootWithoutPathVerifies) {
  TPGX_REQUIRE_HOST_COMPILERS();
  ASSERT_GT(tpg::load_agent(agent_).roots.size(), 1u);
  const ProcessResult r = cli({"codegen", agent_.string(), "-o", out_.string(), "--root", "1",
                               "--name", "one", "--verify", observations_.string(), "--cc",
                               codegen_test::host_compilers()[1], "--arm-gcc", "none"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("200 decisions from 1 root: identical actions"), std::string::npos) << r.out;
  const std::string header = read_file(out_ / "one.h");
  EXPECT_NE(header.find("int one_decide("), std::string::npos);
  EXPECT_EQ(header.find("one_decide_root"), std::string::npos);
  EXPECT_EQ(header.find("one_decide_path"), std::string::npos);
}

// The Makefile builds the replay tool, whose first four columns are `act --all-roots`'s output.
TEST_F(CodegenCli, ReplayToolPrintsWhatActPrints) {
  TPGX_REQUIRE_HOST_COMPILERS();
  ASSERT_EQ(cli({"codegen", agent_.string(), "-o", out_.string(), "--all-roots", "--path",
                 "--arm-gcc", "none"})
                .exit_status,
            0);
  const ProcessResult make = run_process({"make", "-C", out_.string(), "tpg_replay"});
  ASSERT_EQ(make.exit_status, 0) << make.err << make.out;
  const ProcessResult replay = run_process({(out_ / "tpg_replay").string()}, observations_);
  ASSERT_EQ(replay.exit_status, 0) << replay.err;
  const ProcessResult act =
      cli({"act", agent_.string(), "--observations", observations_.string(), "--all-roots"});
  ASSERT_EQ(act.exit_status, 0) << act.err;
  std::istringstream replayed(replay.out), acted(act.out);
  std::string a, b;
  std::getline(acted, b);  // header
  std::size_t lines = 0;
  while (std::getline(replayed, a)) {
    ASSERT_TRUE(std::getline(acted, b));
    EXPECT_EQ(a.substr(0, a.rfind(',')), b) << "line " << lines;
    ++lines;
  }
  EXPECT_FALSE(std::getline(acted, b));
  EXPECT_EQ(lines, 200 * tpg::load_agent(agent_).roots.size());
}

}  // namespace
}  // namespace tpgx::codegen
