// `tpg-explain train --checkpoint DIR --resume` killed with SIGKILL at random moments (anywhere in
// a run: before the first checkpoint, while one is written, while the agent is written) always
// leaves a complete checkpoint and, once resumed, gives the agent of an uninterrupted run.
// tests/train's KilledProcessResumesToTheSameAgent kills at fixed moments after the first
// checkpoint; this one draws the moments (seed printed; TPGX_ROBUSTNESS_SEED repeats a run).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/params.hpp"
#include "core/util/atomic_file.hpp"
#include "tests/common/study_params.hpp"

namespace tpgx {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

pid_t start_cli(const std::vector<std::string>& args) {
  std::vector<std::string> copy = args;
  std::string cli = TPGX_CLI_PATH;
  std::vector<char*> argv{cli.data()};
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen("/dev/null", "w", stderr) || !std::freopen("/dev/null", "w", stdout))
      ::_exit(126);
    ::execv(cli.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A complete checkpoint decodes as CBOR and names its format; a partial one does not decode.
void expect_complete_checkpoint(const fs::path& path) {
  if (!fs::exists(path)) return;
  const std::string bytes = read_file(path);
  nlohmann::json doc;
  ASSERT_NO_THROW(doc = nlohmann::json::from_cbor(bytes)) << path << " is not whole";
  EXPECT_EQ(doc.value("format", ""), "tpg-explain-checkpoint");
}

TEST(KillTraining, RandomMomentsResumeToTheSameAgent) {
  const char* seed_text = std::getenv("TPGX_ROBUSTNESS_SEED");
  const std::uint64_t seed =
      seed_text && *seed_text ? std::strtoull(seed_text, nullptr, 10) : std::random_device{}();
  SCOPED_TRACE("TPGX_ROBUSTNESS_SEED=" + std::to_string(seed));
  std::mt19937_64 rng(seed);

  const fs::path dir =
      fs::temp_directory_path() / ("tpgx_kill_train_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A tiny configuration of the study's parameters.
  tpg::TrainParams p = testing::small_study_params(30, 1, 200, 100);
  p.archivingProbability = 0.05;
  p.nbGenerations = 8;
  write_file_atomic(dir / "params.json", tpg::train_params_to_json(p).dump());
  const std::vector<std::string> base = {
      "train",
      "--env",
      std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json",
      "--params",
      (dir / "params.json").string(),
      "--seed",
      "11",
      "--threads",
      "2"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };

  const auto started = Clock::now();
  ASSERT_EQ(wait_status(start_cli(with({"-o", (dir / "straight.json").string()}))), 0);
  const auto run_time =
      std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - started);

  const fs::path ck = dir / "ck";
  const fs::path resumed = dir / "resumed.json";
  const auto resume_args = with({"-o", resumed.string(), "--checkpoint", ck.string(), "--resume"});
  for (int round = 0; round < 6; ++round) {
    // Anywhere within a whole run's time: the resumed run is shorter, so late draws may find it
    // finished, which must be fine too.
    const auto delay = std::chrono::microseconds(
        std::uniform_int_distribution<std::int64_t>(0, run_time.count())(rng));
    const pid_t pid = start_cli(resume_args);
    std::this_thread::sleep_for(delay);
    ::kill(pid, SIGKILL);
    wait_status(pid);
    expect_complete_checkpoint(ck / "checkpoint.cbor");
    if (fs::exists(resumed)) {
      EXPECT_NO_THROW(tpg::load_agent(resumed)) << "after round " << round;
    }
  }
  ASSERT_EQ(wait_status(start_cli(resume_args)), 0);
  EXPECT_EQ(read_file(dir / "straight.json"), read_file(resumed));
  for (const auto& entry : fs::directory_iterator(ck))
    EXPECT_EQ(entry.path().filename(), "checkpoint.cbor") << "a temporary was left behind";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tpgx
