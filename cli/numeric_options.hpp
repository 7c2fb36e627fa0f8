#pragma once
// Numbers on the command line are checked as text before CLI11 converts them: CLI11 reads "-1"
// into an unsigned option as 2^64 - 1, saturates 2^64 and beyond, and an int option takes any
// sign. Every seed, count, index and thread count goes through integer_in, so a value that does
// not fit is refused (exit 2) with the option and the value named, never reinterpreted.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <limits>
#include <string>

namespace tpgx::cli {

// The most threads any command starts (a thread pool's threads are made up front).
inline constexpr int kMaxThreads = 1024;

// A decimal integer in [min, max], digits only (no sign, no spaces, no exponent).
inline CLI::Validator integer_in(std::uint64_t min,
                                 std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        const std::string range =
            "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
        if (text.empty() || text.size() > 20 ||
            text.find_first_not_of("0123456789") != std::string::npos)
          return "expected " + range + ", found '" + text + "'";
        std::uint64_t value = 0;
        for (const char c : text) {
          const auto digit = static_cast<std::uint64_t>(c - '0');
          if (value > (std::numeric_limits<std::uint64_t>::max() - digit) / 10)
            return "expected " + range + ", found " + text + " (more than 64 bits)";
          value = value * 10 + digit;
        }
        if (value < min || value > max) return "expected " + range + ", found " + text;
        return "";
      },
      "INT in [" + std::to_string(min) + ", " + std::to_string(max) + "]", "integer_in");
}

// --threads: 0 means every core where a command documents it.
inline CLI::Validator thread_count() { return integer_in(0, kMaxThreads); }

}  // namespace tpgx::cli
