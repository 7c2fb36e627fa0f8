// Training over Open MPI processes (docs/distributed.md), with the real mpirun on this machine:
// the agent is byte-identical at any process and thread count, a run resumes at another process
// count, a killed process ends the whole job quickly and leaves nothing behind, and a bad command
// line on one process ends every process with that message, said once.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <thread>
#include <vector>

#include "core/tpg/evolution/params.hpp"
#include "core/tpg/evolution/result_codec.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "tests/common/cli.hpp"
#include "tests/common/study_params.hpp"

namespace tpgx {
namespace {

namespace fs = std::filesystem;
using testing::run_cli;
using testing::ScratchDir;
using testing::shell_word;

// mpirun for a test: oversubscribed (more processes than cores), loopback only, as root if need be.
std::string mpirun(int processes) {
  if (::geteuid() == 0) {
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
  return std::string(TPGX_MPIRUN) + " -n " + std::to_string(processes) +
         " --oversubscribe --mca btl self,vader --mca oob_tcp_if_include lo ";
}

// The CLI under mpirun (stdout and stderr captured under `dir`).
testing::CliResult run_mpi(const ScratchDir& dir, int processes, const std::string& args) {
  const auto out = dir / "mpi_stdout.txt", err = dir / "mpi_stderr.txt";
  const std::string command = mpirun(processes) + shell_word(TPGX_CLI_PATH) + " " + args + " >" +
                              shell_word(out.string()) + " 2>" + shell_word(err.string());
  const int raw = std::system(command.c_str());
  testing::CliResult r;
  r.code = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = testing::read_text(out);
  r.err = testing::read_text(err);
  return r;
}

// A small run of the study's parameters (a few seconds), in one of the three rule sets, or with
// tpg-explain's search keys (tournament parents, action-profile niches, mirrored edges, crossover,
// cubed fitness sharing).
std::string write_params(const ScratchDir& dir, const std::string& variant) {
  tpg::TrainParams p = testing::small_study_params(40, 2, 300, 200);
  p.archivingProbability = 0.05;
  p.nbGenerations = 4;
  if (variant == "gegelati") p.evolution = tpg::EvolutionMode::kGegelati14;
  if (variant == "validation") {
    p.doValidation = true;
    p.nbValidationEpisodes = 20;
    p.nbValidatedRootsPerGeneration = 3;
  }
  if (variant == "search") {
    p.parentTournamentSize = 3;
    p.actionProfileNiches = true;
    p.pMirrorEdge = 0.5;
    p.pTeamCrossover = 0.5;
    p.pProgramCrossover = 0.5;
    p.fitnessSharing = true;
    p.fitnessSharingExponent = 3.0;
  }
  const fs::path path = dir / ("params_" + variant + ".json");
  write_file_atomic(path, tpg::train_params_to_json(p).dump());
  return path.string();
}

std::string train_args(const std::string& params, const fs::path& out, int threads) {
  return "train --env " +
         shell_word(std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json") + " --params " +
         shell_word(params) + " --seed 3 --threads " + std::to_string(threads) + " -o " +
         shell_word(out.string());
}

TEST(Distributed, TheAgentIsByteIdenticalAtAnyProcessAndThreadCount) {
  ScratchDir dir("mpi_identity");
  std::string default_agent;
  for (const std::string variant : {"default", "gegelati", "validation", "search"}) {
    const std::string params = write_params(dir, variant);
    ASSERT_EQ(run_cli(dir.path(), train_args(params, dir / "alone.json", 1)).code, 0) << variant;
    const std::string alone = testing::read_text(dir / "alone.json");
    ASSERT_FALSE(alone.empty());
    if (variant == "default") default_agent = alone;
    // The search keys change the run (else this variant would test nothing new).
    if (variant == "search") {
      EXPECT_NE(alone, default_agent);
    }
    // processes x threads: 1x2 without MPI, then 2x1 and 3x1 (and 4x1 for the default rules).
    ASSERT_EQ(run_cli(dir.path(), train_args(params, dir / "threads.json", 2)).code, 0);
    EXPECT_EQ(testing::read_text(dir / "threads.json"), alone) << variant << " 1x2";
    for (int n : {2, 3, 4}) {
      if (n == 4 && variant != "default") continue;
      const auto r = run_mpi(dir, n, train_args(params, dir / "mpi.json", 1));
      ASSERT_EQ(r.code, 0) << variant << " " << n << "x1: " << r.err;
      EXPECT_EQ(testing::read_text(dir / "mpi.json"), alone) << variant << " " << n << "x1";
      EXPECT_NE(r.err.find("training over " + std::to_string(n) + " processes"), std::string::npos)
          << r.err;
      fs::remove(dir / "mpi.json");
    }
  }
}

TEST(Distributed, ARunResumesAtAnotherProcessCount) {
  ScratchDir dir("mpi_resume");
  const std::string params = write_params(dir, "default");
  ASSERT_EQ(run_cli(dir.path(), train_args(params, dir / "straight.json", 1)).code, 0);
  const std::string ck = " --checkpoint " + shell_word((dir / "ck").string());
  ASSERT_EQ(
      run_mpi(dir, 2, train_args(params, dir / "half.json", 1) + ck + " --generations 2").code, 0);
  const auto r = run_mpi(dir, 3, train_args(params, dir / "resumed.json", 1) + ck + " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("after generation 2"), std::string::npos) << r.err;
  EXPECT_EQ(testing::read_text(dir / "resumed.json"), testing::read_text(dir / "straight.json"));
}

// The tpg-explain processes (not mpirun) whose command line holds `marker`.
std::vector<pid_t> training_processes(const std::string& marker) {
  std::vector<pid_t> pids;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = testing::read_text(entry.path() / "cmdline");
    const std::string argv0 = cmdline.substr(0, cmdline.find('\0'));
    if (argv0.size() >= 11 && argv0.compare(argv0.size() - 11, 11, "tpg-explain") == 0 &&
        cmdline.find(marker) != std::string::npos)
      pids.push_back(static_cast<pid_t>(std::stol(name)));
  }
  std::sort(pids.begin(), pids.end());
  return pids;
}

TEST(Distributed, AKilledProcessEndsTheJobQuicklyAndLeavesNothing) {
  ScratchDir dir("mpi_kill");
  const std::string params = write_params(dir, "default");
  const fs::path marker = dir / "killed-run-output.json";  // names this test's processes
  const std::string command =
      mpirun(2) + shell_word(TPGX_CLI_PATH) + " " + train_args(params, marker, 1) +
      " --generations 100000 --checkpoint " + shell_word((dir / "ck").string()) + " >/dev/null 2>" +
      shell_word((dir / "err.txt").string()) + "; echo $? > " +
      shell_word((dir / "status.txt").string());
  std::thread job([&] { std::system(command.c_str()); });
  // Wait for a first checkpoint, then kill one of the two processes.
  for (int i = 0; i < 600 && !fs::exists(dir / "ck" / "checkpoint.cbor"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(fs::exists(dir / "ck" / "checkpoint.cbor"));
  const std::vector<pid_t> running = training_processes(marker.string());
  ASSERT_EQ(running.size(), 2u);
  const pid_t victim = running.back();
  const auto killed_at = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  job.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  EXPECT_LT(seconds, 20.0) << "the job should end within seconds of losing a process";
  EXPECT_NE(testing::read_text(dir / "status.txt"), "0\n");
  EXPECT_TRUE(training_processes(marker.string()).empty()) << "processes left behind";
  // The last checkpoint is whole: the run resumes from it (alone, one more generation).
  const auto resumed =
      run_cli(dir.path(), train_args(params, dir / "after.json", 1) + " --checkpoint " +
                              shell_word((dir / "ck").string()) + " --resume --generations 1");
  EXPECT_NE(resumed.err.find("resumed from"), std::string::npos) << resumed.err;
}

TEST(Distributed, ABadCommandLineOnOneProcessEndsEveryProcessWithItsMessageOnce) {
  ScratchDir dir("mpi_badarg");
  const std::string params = write_params(dir, "default");
  // Two programs in one job (MPMD): the second one's environment file does not exist.
  const std::string good = shell_word(TPGX_CLI_PATH) + " " + train_args(params, dir / "x.json", 1);
  std::string bad = good;
  bad.replace(bad.find("examples/envs/static50.json"), 27, "examples/envs/missing.json");
  const std::string command = mpirun(1) + good + " : -n 1 " + bad + " >/dev/null 2>" +
                              shell_word((dir / "err.txt").string());
  const auto start = std::chrono::steady_clock::now();
  const int raw = std::system(command.c_str());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 60.0);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 2);
  const std::string err = testing::read_text(dir / "err.txt");
  const std::string message = "--env: File does not exist";
  ASSERT_NE(err.find(message), std::string::npos) << err;
  EXPECT_EQ(err.find(message), err.rfind(message)) << "said once: " << err;
  EXPECT_FALSE(fs::exists(dir / "x.json"));
}

TEST(Distributed, PpoIsRefusedUnderMpirun) {
  ScratchDir dir("mpi_ppo");
  const auto r =
      run_mpi(dir, 2,
              "train --algo ppo --env " +
                  shell_word(std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json") +
                  " --steps 1000 --seed 1 -o " + shell_word((dir / "m.json").string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--algo ppo trains in one process"), std::string::npos) << r.err;
}

// What processes exchange: a result decodes to exactly what was encoded (NaN payloads and
// infinities included), and damaged bytes are refused.
TEST(ResultCodec, RoundTripsBitForBitAndRefusesDamage) {
  tpg::EpisodeResult r;
  r.score = -12.5;
  r.steps = 1199;
  r.observations = {{0.25, 1.0, std::numeric_limits<double>::quiet_NaN()}, {0.0, -0.0, 1e-310}};
  r.bids = {{{3, std::numeric_limits<double>::infinity()}}, {{0, -1.5}, {7, 2.0}}};
  const std::string bytes = tpg::encode_result(r);
  const tpg::EpisodeResult back = tpg::decode_result(bytes, 3);
  EXPECT_EQ(tpg::encode_result(back), bytes);
  EXPECT_EQ(back.steps, 1199u);
  EXPECT_TRUE(std::isnan(back.observations[0][2]));
  EXPECT_TRUE(std::signbit(back.observations[1][1]));
  EXPECT_EQ(back.bids[1][1].first, 7u);
  EXPECT_THROW(tpg::decode_result(bytes.substr(0, bytes.size() - 1), 3), std::runtime_error);
  EXPECT_THROW(tpg::decode_result(bytes + "x", 3), std::runtime_error);
  EXPECT_THROW(tpg::decode_result(bytes, 4), std::runtime_error);
  // With actionProfileNiches a result carries its action counts after the records.
  r.action_counts = {0, 17, 4000000000u};
  const std::string counted = tpg::encode_result(r);
  EXPECT_EQ(tpg::decode_result(counted, 3, 3).action_counts, r.action_counts);
  EXPECT_THROW(tpg::decode_result(counted, 3), std::runtime_error);
  EXPECT_THROW(tpg::decode_result(counted, 3, 4), std::runtime_error);
  EXPECT_EQ(tpg::decode_scores(tpg::encode_scores({1.5, -25})), (std::vector<double>{1.5, -25}));
}

}  // namespace
}  // namespace tpgx
