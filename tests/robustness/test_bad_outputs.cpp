// Outputs that cannot or must not be written (issue 23), through the real tpg-explain: a missing
// folder or a directory as -o, -o naming an input, report -o onto someone else's folder. Each is
// bad input (exit status 2), and nothing is overwritten or deleted.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/util/atomic_file.hpp"
#include "tests/common/cli.hpp"

namespace tpgx {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

const std::string kSource = TPGX_SOURCE_DIR;

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(BadOutputs, OutputsThatCannotOrMustNotBeWrittenAreBadInput) {
  const ScratchDir dir("bad_outputs");
  const std::string agent = testing::shell_word(kSource + "/examples/agents/static50.json");
  const std::string env = testing::shell_word(kSource + "/examples/envs/static50.json");
  // -o into a missing folder, or onto a directory: exit 2, the path named.
  testing::CliResult r =
      testing::run_cli(dir.path(), "import " + agent + " -o " +
                                       testing::shell_word((dir / "missing/a.json").string()));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  r = testing::run_cli(dir.path(),
                       "import " + agent + " -o " + testing::shell_word(dir.path().string()));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  // -o equal to the input: refused, the input left as it was.
  const fs::path copy = dir / "agent.json";
  fs::copy_file(kSource + "/examples/agents/static50.json", copy);
  const std::string before = read_file(copy);
  r = testing::run_cli(dir.path(),
                       "prune " + testing::shell_word(copy.string()) + " --env " + env + " -o " +
                           testing::shell_word((dir.path() / "." / "agent.json").string()));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is the input"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(copy), before);
  // report -o onto a folder of someone else's files: refused, the files kept.
  const fs::path foreign = dir / "photos";
  fs::create_directories(foreign);
  write_text(foreign / "holiday.jpg", "not ours");
  r = testing::run_cli(dir.path(), "report " + agent + " --env " + env + " -o " +
                                       testing::shell_word(foreign.string()));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("holiday.jpg"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(foreign / "holiday.jpg"));
}

// Nothing to write is bad input too (it was "no evaluated root yet", exit 3).
TEST(BadCommandLines, ZeroGenerationsIsBadInput) {
  const ScratchDir dir("zero_generations");
  const testing::CliResult r = testing::run_cli(
      dir.path(),
      "train --env " + testing::shell_word(kSource + "/examples/envs/static50.json") +
          " --params " + testing::shell_word(kSource + "/examples/params/study_best.json") +
          " --seed 1 --generations 0 -o " + testing::shell_word((dir / "agent.json").string()));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--generations"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "agent.json"));
}

}  // namespace
}  // namespace tpgx

namespace tpgx {
namespace {

// Numbers on the command line that do not fit (a sign on a count, 2^64, an exponent, thread
// counts no machine has) are refused as bad input naming the option, never reinterpreted
// (CLI11 alone reads "-1" into an unsigned seed as 2^64 - 1 and saturates 2^64).
TEST(BadOutputs, NumericOptionsThatDoNotFitAreRefused) {
  const testing::ScratchDir dir("bad_numbers");
  const std::string agent = testing::shell_word(kSource + "/examples/agents/static50.json");
  const std::string env = testing::shell_word(kSource + "/examples/envs/static50.json");
  const std::string params = testing::shell_word(kSource + "/examples/params/study_best.json");
  const std::string out = testing::shell_word((dir / "out.json").string());
  const struct {
    std::string args;
    const char* option;
  } cases[] = {
      {"eval " + agent + " --env " + env + " --seeds 0..1 --threads -3", "--threads"},
      {"eval " + agent + " --env " + env + " --seeds 0..1 --threads 100000", "--threads"},
      {"eval " + agent + " --env " + env + " --seeds 0..1 --root -1", "--root"},
      {"train --env " + env + " --params " + params + " --seed 1 --generations -5 -o " + out,
       "--generations"},
      {"train --env " + env + " --params " + params + " --seed 1 --generations 0 -o " + out,
       "--generations"},
      {"train --env " + env + " --params " + params + " --seed -1 -o " + out, "--seed"},
      {"train --algo ppo --env " + env + " --steps -100 --seed 1 -o " + out, "--steps"},
      {"trace " + agent + " --env " + env + " --seed 18446744073709551616 -o " + out, "--seed"},
      {"forest --env " + env + " --seed 1e3", "--seed"},
      {"stats " + agent + " --env " + env + " --seeds 0..0 --root 2147483648", "--root"},
  };
  for (const auto& c : cases) {
    const testing::CliResult r = testing::run_cli(dir.path(), c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(std::string(c.option) + ": expected an integer in ["), std::string::npos)
        << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.json")) << c.args;
  }
  // The largest seed is a seed like any other.
  const testing::CliResult ok = testing::run_cli(dir.path(), "forest --env " + env +
                                                                 " --seed 18446744073709551615");
  EXPECT_EQ(ok.code, 0) << ok.err;
}

}  // namespace
}  // namespace tpgx
