// Crash-safe output (docs/contributing.md): a process killed with SIGKILL at random moments while
// it rewrites a file (write_file_atomic) or a folder (write_directory_atomic) leaves the old
// complete content or the new complete content, never a partial one. A killed writer may leave
// its temporary ("NAME.tmp.PID.HEX") behind; the next process that writes into the folder
// removes it. The seed of the kill moments is printed; TPGX_ROBUSTNESS_SEED repeats a run.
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

#include "core/util/atomic_file.hpp"
#include "tests/robustness/kill_write_content.hpp"

namespace tpgx {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kBytes = 2u << 20;  // big enough that a kill often lands inside a write

std::uint64_t kill_seed() {
  if (const char* s = std::getenv("TPGX_ROBUSTNESS_SEED"); s && *s)
    return std::strtoull(s, nullptr, 10);
  return std::random_device{}();
}

pid_t start_writer(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  const std::string exe = TPGX_KILL_WRITER_PATH;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

int run_writer(const std::vector<std::string>& args) {
  const pid_t pid = start_writer(args);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void kill_after(pid_t pid, std::chrono::microseconds delay) {
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

bool is_one_of_the_contents(const std::string& s) {
  return s == testing::kill_write_content(0, kBytes) || s == testing::kill_write_content(1, kBytes);
}

std::vector<std::string> others_than(const fs::path& dir, const std::string& name) {
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename() != name) found.push_back(entry.path().filename().string());
  return found;
}

class KillDuringWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    seed_ = kill_seed();
    dir_ = fs::temp_directory_path() / ("tpgx_kill_write_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Times one whole writer process (start, one write, exit), so that kills land from the start of
  // the process to a few writes in, however fast this machine's disk is.
  void time_one_write(const std::vector<std::string>& args) {
    const auto start = std::chrono::steady_clock::now();
    ASSERT_EQ(run_writer(args), 0);
    one_write_ = std::chrono::duration_cast<std::chrono::microseconds>(
        std::chrono::steady_clock::now() - start);
  }
  std::chrono::microseconds next_delay() {
    return std::chrono::microseconds(
        std::uniform_int_distribution<std::int64_t>(0, 3 * one_write_.count())(rng_));
  }
  std::chrono::microseconds one_write_{20000};
  std::uint64_t seed_ = 0;
  std::mt19937_64 rng_{seed_};
  fs::path dir_;
};

TEST_F(KillDuringWrite, FileIsOldOrNewNeverPartial) {
  rng_.seed(seed_);
  SCOPED_TRACE("TPGX_ROBUSTNESS_SEED=" + std::to_string(seed_));
  const fs::path target = dir_ / "agent.json";
  const std::string size = std::to_string(kBytes);
  time_one_write({"file", (dir_ / "timing.bin").string(), size, "1"});
  fs::remove(dir_ / "timing.bin");
  int seen = 0;
  for (int round = 0; round < 20; ++round) {
    kill_after(start_writer({"file", target.string(), size}), next_delay());
    if (!fs::exists(target)) {
      ASSERT_EQ(seen, 0) << "the target went missing after round " << round;
      continue;
    }
    ++seen;
    ASSERT_TRUE(is_one_of_the_contents(read_file(target))) << "partial file after round " << round;
    // Whatever is left besides the target is a temporary of the killed writer (at most the one of
    // the last writer, plus the previous one's when the last died before its first write).
    const auto left = others_than(dir_, "agent.json");
    EXPECT_LE(left.size(), 2u);
    for (const std::string& name : left)
      EXPECT_NE(name.find("agent.json.tmp."), std::string::npos) << name;
  }
  EXPECT_GT(seen, 0) << "no write ever completed: the kills came too early";
  // The next writer cleans up the killed ones' temporaries.
  ASSERT_EQ(run_writer({"file", target.string(), size, "1"}), 0);
  EXPECT_TRUE(is_one_of_the_contents(read_file(target)));
  EXPECT_TRUE(others_than(dir_, "agent.json").empty());
}

TEST_F(KillDuringWrite, FolderIsOldOrNewNeverPartialNorMissing) {
  rng_.seed(seed_ + 1);
  SCOPED_TRACE("TPGX_ROBUSTNESS_SEED=" + std::to_string(seed_));
  const fs::path target = dir_ / "report";
  const std::string size = std::to_string(kBytes);
  // A complete first version, so the folder must exist from now on.
  time_one_write({"dir", target.string(), size, "1"});
  for (int round = 0; round < 20; ++round) {
    kill_after(start_writer({"dir", target.string(), size}), next_delay());
    ASSERT_TRUE(fs::is_directory(target)) << "the folder went missing after round " << round;
    const std::string a = read_file(target / "a.bin");
    ASSERT_TRUE(is_one_of_the_contents(a)) << "partial a.bin after round " << round;
    ASSERT_EQ(read_file(target / "b.bin"), a)
        << "a folder mixing two versions after round " << round;
    EXPECT_EQ(others_than(target, "a.bin"), std::vector<std::string>{"b.bin"});
  }
  ASSERT_EQ(run_writer({"dir", target.string(), size, "1"}), 0);
  EXPECT_TRUE(others_than(dir_, "report").empty());
}

TEST(StaleTemporaries, ALiveWritersTemporaryAndLookalikesAreKept) {
  const fs::path dir = fs::temp_directory_path() / ("tpgx_stale_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A temporary of this (live) process's parent, a user's file that only looks similar, and one
  // of a process that cannot exist (pid beyond pid_max).
  const std::string live = "x.json.tmp." + std::to_string(::getppid()) + ".00000000000000ab";
  const std::string lookalike = "notes.tmp.1.txt";
  const std::string dead = "x.json.tmp.2147483646.00000000000000cd";
  for (const std::string& name : {live, lookalike, dead}) write_file_atomic(dir / name, "x");
  // The first write into the folder above already happened (the line before), so use a new
  // process: the writer helper.
  ASSERT_EQ(run_writer({"file", (dir / "x.json").string(), "10", "1"}), 0);
  EXPECT_TRUE(fs::exists(dir / live));
  EXPECT_TRUE(fs::exists(dir / lookalike));
  EXPECT_FALSE(fs::exists(dir / dead));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tpgx
