#pragma once
// C compilers around the generated library: building it for the host (the replay tool that
// verification runs) and for a Cortex-M4 (the sizes of the embedded budget report). Programs are
// started with posix_spawnp, never through a shell.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "codegen/c_library.hpp"

namespace tpgx::codegen {

struct ProcessResult {
  int exit_status = -1;  // -1 when the program could not start or died of a signal
  std::string out, err;
};

// Runs argv (argv[0] searched in PATH) with standard input from `input` (none: /dev/null).
ProcessResult run_process(const std::vector<std::string>& argv,
                          const std::filesystem::path& input = {});

// Whether `program` is an executable path or found in PATH.
bool program_available(const std::string& program);

// A fresh folder under the system's temporary folder, removed with everything in it.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& purpose);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Writes the library's files into `dir` (plain writes: for build folders, not user output).
void write_library_files(const GeneratedLibrary& library, const std::filesystem::path& dir);

// Builds PREFIX_replay from `dir` (which holds the library's files) with host compiler `cc`,
// the strict flags and `optimisation` (e.g. "-O2"). Throws std::runtime_error with the
// compiler's messages when it fails. Returns the executable's path.
std::filesystem::path build_replay(const GeneratedLibrary& library,
                                   const std::filesystem::path& dir, const std::string& cc,
                                   const std::string& optimisation = "-O2");

// The first line of `compiler --version`.
std::string compiler_version(const std::string& compiler);

struct CortexM4Build {
  std::string compiler, version;
  std::vector<std::string> flags;
  std::size_t text = 0, rodata = 0, data = 0, bss = 0;  // bytes of the library's object
  std::size_t stack = 0;  // deepest call chain of the library's own functions (libm excluded)
  // Bytes a firmware grows by when it calls PREFIX_decide: the library with the libm and
  // soft-float routines it pulls in (newlib-nano, sections garbage-collected).
  std::optional<std::size_t> linked_code, linked_data;
};

// Compiles the library for a Cortex-M4F with `compiler` (arm-none-eabi-gcc) and sizes it.
// Empty when the compiler is absent; throws std::runtime_error when it fails.
std::optional<CortexM4Build> build_for_cortex_m4(const GeneratedLibrary& library,
                                                 const std::string& compiler);

}  // namespace tpgx::codegen
