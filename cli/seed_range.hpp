#pragma once
// "A..B" seed ranges (inclusive) on the command line.
#include <cstdint>
#include <string>

#include "core/util/json_config.hpp"

namespace tpgx::cli {

struct SeedRange {
  std::uint64_t first = 0, last = 99;
  std::uint64_t count() const { return last - first + 1; }
};

// Throws tpgx::ConfigError naming the option on a malformed or empty range.
inline SeedRange parse_seed_range(const std::string& text, const std::string& option = "--seeds") {
  const auto dots = text.find("..");
  auto number = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
      throw tpgx::ConfigError(option + ": '" + text +
                              "' is not a range A..B of non-negative integers");
    return std::stoull(s);
  };
  SeedRange r;
  if (dots == std::string::npos) {
    r.first = r.last = number(text);
  } else {
    r.first = number(text.substr(0, dots));
    r.last = number(text.substr(dots + 2));
  }
  if (r.last < r.first) throw tpgx::ConfigError(option + ": '" + text + "' is an empty range");
  return r;
}

}  // namespace tpgx::cli
