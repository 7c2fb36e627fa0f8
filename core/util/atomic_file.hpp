#pragma once
// Crash-safe output: every file the tool writes goes to a temporary file in the target's folder,
// is flushed to disk, and is renamed over the target, so a reader sees the old complete file or
// the new complete file, never a partial one.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace tpgx {

// Writes `content` to `path` atomically. Throws tpgx::ConfigError when the folder is missing or
// `path` is a directory (bad input), std::runtime_error naming the path on other failures.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Reads a whole file. Throws std::runtime_error naming the path when it cannot be read.
std::string read_file(const std::filesystem::path& path);

// Writes a whole directory atomically: `fill` populates a fresh temporary sibling directory,
// which then replaces `dir` (the previous content, if any, is removed after the swap). Throws
// tpgx::ConfigError when the parent folder is missing or `dir` is a file.
void write_directory_atomic(const std::filesystem::path& dir,
                            const std::function<void(const std::filesystem::path&)>& fill);

}  // namespace tpgx
