#include "core/util/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/util/json_config.hpp"

namespace tpgx {
namespace fs = std::filesystem;

namespace {
std::string unique_suffix() {
  static thread_local std::mt19937_64 gen{std::random_device{}() ^
                                          static_cast<std::uint64_t>(::getpid())};
  std::ostringstream s;
  s << ".tmp." << ::getpid() << "." << std::hex << std::setw(16) << std::setfill('0') << gen();
  return s.str();
}

// A process killed between creating its temporary and renaming it leaves "NAME.tmp.PID.HEX"
// (or a directory of that name, or "NAME.tmp.PID.HEX.old") behind. The first write of a process
// into a folder removes those whose writer process no longer exists; a live writer's are kept.
void remove_stale_temporaries(const fs::path& dir) {
  static std::mutex mutex;
  static std::set<std::string> cleaned;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!cleaned.insert(fs::absolute(dir).lexically_normal().string()).second) return;
  }
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos) continue;
    char* rest = nullptr;
    const long pid = std::strtol(name.c_str() + at + 5, &rest, 10);
    if (pid <= 0 || rest == nullptr || *rest != '.') continue;
    const std::string tail(rest + 1);  // 16 hex digits, then nothing or ".old"
    if ((tail.size() != 16 && tail != tail.substr(0, 16) + ".old") ||
        tail.find_first_not_of("0123456789abcdef") < 16)
      continue;
    if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    fs::remove_all(it->path(), ignored);
  }
}

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what + ": " + std::strerror(errno));
}
}  // namespace

// A missing folder or a directory in place of the file is the caller's mistake (bad input, exit
// status 2), not a failure of the machine: say so before anything is created.
void check_file_target(const fs::path& path, const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw ConfigError(path.string() + ": cannot write: folder " + dir.string() +
                      (fs::exists(dir, ec) ? " is not a directory" : " does not exist"));
  if (fs::is_directory(path, ec))
    throw ConfigError(path.string() + ": cannot write: it is a directory, not a file");
}

void write_file_atomic(const fs::path& path, std::string_view content) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  check_file_target(path, dir);
  remove_stale_temporaries(dir);
  const fs::path tmp = dir / (path.filename().string() + unique_suffix());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot create temporary file");
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int saved = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      errno = saved;
      fail(path, "cannot write");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    fail(path, "cannot flush");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    errno = saved;
    fail(path, "cannot rename into place");
  }
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path.string() + ": read error");
  return s.str();
}

void write_directory_atomic(const fs::path& dir, const std::function<void(const fs::path&)>& fill) {
  // "out/" names the folder "out": drop trailing separators before splitting off the parent.
  fs::path clean = dir;
  while (!clean.has_filename() && clean.has_parent_path() && clean.parent_path() != clean)
    clean = clean.parent_path();
  const std::string name = clean.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw ConfigError(dir.string() + ": cannot write: name a folder to create, not " +
                      (name.empty() ? std::string("the root") : "'" + name + "'"));
  const fs::path parent = clean.has_parent_path() ? clean.parent_path() : fs::path(".");
  const fs::path target = parent / name;
  std::error_code ec_check;
  if (!fs::is_directory(parent, ec_check))
    throw ConfigError(dir.string() + ": cannot write: folder " + parent.string() +
                      (fs::exists(parent, ec_check) ? " is not a directory" : " does not exist"));
  if (fs::exists(target, ec_check) && !fs::is_directory(target, ec_check))
    throw ConfigError(dir.string() + ": cannot write: it is a file, not a directory");
  remove_stale_temporaries(parent);
  const fs::path tmp = parent / (name + unique_suffix());
  fs::create_directories(tmp);
  try {
    fill(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  std::error_code ec;
  // Swap in one step where the kernel can (Linux renameat2), so `dir` never goes missing: after
  // the exchange `tmp` holds the previous content.
  if (fs::is_directory(target) &&
      ::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(tmp, ec);
    return;
  }
  const fs::path old = parent / (name + unique_suffix() + ".old");
  const bool had_old = fs::exists(target);
  if (had_old) fs::rename(target, old);
  fs::rename(tmp, target);
  if (had_old) fs::remove_all(old, ec);
}

}  // namespace tpgx
