#include "codegen/toolchain.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>

#include "codegen/support_files.hpp"

extern char** environ;

namespace tpgx::codegen {

namespace fs = std::filesystem;

namespace {

std::string read_stream(std::FILE* f) {
  std::string s;
  std::rewind(f);
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) s.append(buffer, n);
  return s;
}

std::string quoted(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

// Runs a compiler; a failure is an error carrying its command and messages.
void run_or_throw(const std::vector<std::string>& argv) {
  const ProcessResult r = run_process(argv);
  if (r.exit_status != 0)
    throw std::runtime_error("`" + quoted(argv) + "` failed (status " +
                             std::to_string(r.exit_status) + "):\n" + r.err + r.out);
}

// Bytes per section kind from `size -A FILE`: .text*, .rodata*, .data*, .bss*.
std::map<std::string, std::size_t> section_sizes(const std::string& size_tool,
                                                 const fs::path& file) {
  const ProcessResult r = run_process({size_tool, "-A", file.string()});
  if (r.exit_status != 0) throw std::runtime_error(size_tool + " failed on " + file.string());
  std::map<std::string, std::size_t> kinds;
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream cells(line);
    std::string name;
    std::size_t bytes = 0;
    if (!(cells >> name >> bytes) || name.empty() || name[0] != '.') continue;
    for (const char* kind : {".text", ".rodata", ".data", ".bss"})
      if (name.rfind(kind, 0) == 0) kinds[kind] += bytes;
  }
  return kinds;
}

// The deepest chain public function -> PREFIX_run -> program function, from -fstack-usage.
std::size_t stack_chain(const fs::path& su_file, const std::string& prefix) {
  std::ifstream in(su_file);
  std::size_t public_max = 0, run = 0, program_max = 0;
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t tab = line.find('\t');
    const std::size_t colon = line.rfind(':', tab);
    if (tab == std::string::npos || colon == std::string::npos) continue;
    const std::string function = line.substr(colon + 1, tab - colon - 1);
    const std::size_t bytes = std::strtoul(line.c_str() + tab + 1, nullptr, 10);
    if (function == prefix + "_run")
      run = bytes;
    else if (function.rfind(prefix + "_p", 0) == 0)
      program_max = std::max(program_max, bytes);
    else
      public_max = std::max(public_max, bytes);
  }
  return public_max + run + program_max;
}

std::string firmware_main(const GeneratedLibrary& lib, bool call_decide) {
  const std::string& p = lib.options.prefix;
  const std::string P = macro_prefix(p);
  const std::string t(c_type(lib.options.precision));
  std::ostringstream s;
  s << "#include \"" << p << ".h\"\n"
    << "volatile " << t << " tpgx_input[" << P << "_OBSERVATION_SIZE];\n"
    << "volatile int tpgx_output;\n"
    << "int main(void) {\n  " << t << " x[" << P << "_OBSERVATION_SIZE];\n  int i;\n"
    << "  for (i = 0; i < " << P << "_OBSERVATION_SIZE; ++i) x[i] = tpgx_input[i];\n"
    << (call_decide ? "  tpgx_output = " + p + "_decide(x);\n" : "  tpgx_output = (int)x[0];\n")
    << "  return 0;\n}\n";
  return s.str();
}

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const fs::path& input) {
  ProcessResult result;
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  if (!out || !err) {
    if (out) std::fclose(out);
    if (err) std::fclose(err);
    throw std::runtime_error("cannot create temporary files to run " + argv.at(0));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string in = input.empty() ? "/dev/null" : input.string();
  posix_spawn_file_actions_addopen(&actions, 0, in.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fileno(out), 1);
  posix_spawn_file_actions_adddup2(&actions, fileno(err), 2);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned == 0) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_stream(out);
    result.err = read_stream(err);
  } else {
    result.err = argv[0] + ": cannot run it";
  }
  std::fclose(out);
  std::fclose(err);
  return result;
}

bool program_available(const std::string& program) {
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && ::access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

ScratchDir::ScratchDir(const std::string& purpose) {
  std::string pattern = (fs::temp_directory_path() / ("tpgx-" + purpose + "-XXXXXX")).string();
  if (!::mkdtemp(pattern.data()))
    throw std::runtime_error("cannot create a temporary folder " + pattern);
  path_ = pattern;
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

void write_library_files(const GeneratedLibrary& library, const fs::path& dir) {
  for (const GeneratedFile& f : library.files) {
    std::ofstream out(dir / f.name, std::ios::binary);
    out << f.content;
    if (!out) throw std::runtime_error("cannot write " + (dir / f.name).string());
  }
}

fs::path build_replay(const GeneratedLibrary& library, const fs::path& dir, const std::string& cc,
                      const std::string& optimisation) {
  const std::string& p = library.options.prefix;
  const fs::path exe = dir / (p + "_replay");
  std::vector<std::string> argv{cc};
  argv.insert(argv.end(), std::begin(kStrictCFlags), std::end(kStrictCFlags));
  argv.push_back(optimisation);
  argv.insert(argv.end(), {(dir / (p + "_replay.c")).string(), (dir / (p + ".c")).string(), "-o",
                           exe.string(), "-lm"});
  run_or_throw(argv);
  return exe;
}

std::string compiler_version(const std::string& compiler) {
  const ProcessResult r = run_process({compiler, "--version"});
  return r.out.substr(0, r.out.find('\n'));
}

std::optional<CortexM4Build> build_for_cortex_m4(const GeneratedLibrary& library,
                                                 const std::string& compiler) {
  if (!program_available(compiler)) return std::nullopt;
  std::string size_tool = compiler;
  if (size_tool.size() >= 3 && size_tool.compare(size_tool.size() - 3, 3, "gcc") == 0)
    size_tool.replace(size_tool.size() - 3, 3, "size");
  const std::string& p = library.options.prefix;
  ScratchDir dir("codegen-m4");
  write_library_files(library, dir.path());
  CortexM4Build b;
  b.compiler = compiler;
  b.version = compiler_version(compiler);
  b.flags.assign(std::begin(kCortexM4Flags), std::end(kCortexM4Flags));
  std::vector<std::string> base{compiler};
  base.insert(base.end(), std::begin(kStrictCFlags), std::end(kStrictCFlags));
  base.insert(base.end(), b.flags.begin(), b.flags.end());
  base.insert(base.end(), {"-ffunction-sections", "-fdata-sections"});

  const fs::path object = dir.path() / (p + ".o");
  std::vector<std::string> compile = base;
  compile.insert(compile.end(), {"-fstack-usage", "-c", (dir.path() / (p + ".c")).string(), "-o",
                                 object.string()});
  run_or_throw(compile);
  auto kinds = section_sizes(size_tool, object);
  b.text = kinds[".text"];
  b.rodata = kinds[".rodata"];
  b.data = kinds[".data"];
  b.bss = kinds[".bss"];
  b.stack = stack_chain(dir.path() / (p + ".su"), p);

  // The firmware's growth: a main that calls PREFIX_decide against one that does not.
  std::size_t code[2] = {0, 0}, data[2] = {0, 0};
  for (int with = 0; with < 2; ++with) {
    const fs::path main_c = dir.path() / ("main" + std::to_string(with) + ".c");
    std::ofstream(main_c) << firmware_main(library, with == 1);
    const fs::path elf = dir.path() / ("firmware" + std::to_string(with) + ".elf");
    std::vector<std::string> link = base;
    link.insert(link.end(), {"--specs=nano.specs", "--specs=nosys.specs", "-Wl,--gc-sections",
                             main_c.string()});
    if (with) link.push_back((dir.path() / (p + ".c")).string());
    link.insert(link.end(), {"-lm", "-o", elf.string()});
    if (run_process(link).exit_status != 0) return b;  // no newlib: the object's sizes only
    kinds = section_sizes(size_tool, elf);
    code[with] = kinds[".text"] + kinds[".rodata"];
    data[with] = kinds[".data"] + kinds[".bss"];
  }
  b.linked_code = code[1] - code[0];
  b.linked_data = data[1] - data[0];
  return b;
}

}  // namespace tpgx::codegen
