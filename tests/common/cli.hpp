#pragma once
// Running the real tpg-explain from a test: exit status, stdout and stderr. The program's path
// is TPGX_CLI_PATH (a compile definition of every test), never found on PATH.
#include <sys/wait.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tpgx::testing {

struct CliResult {
  int code = -1;  // exit status, -1 when killed by a signal
  std::string out, err;
};

// A path or argument as one shell word.
inline std::string shell_word(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `tpg-explain ARGS` (ARGS already shell words) with its output captured under `scratch`.
inline CliResult run_cli(const std::filesystem::path& scratch, const std::string& args) {
  const auto out = scratch / "cli_stdout.txt", err = scratch / "cli_stderr.txt";
  const std::string command = shell_word(TPGX_CLI_PATH) + " " + args + " >" +
                              shell_word(out.string()) + " 2>" + shell_word(err.string());
  const int raw = std::system(command.c_str());
  CliResult r;
  r.code = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

// A fresh folder for one test, removed at the end.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("tpgx_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace tpgx::testing
