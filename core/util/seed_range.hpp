#pragma once
// Forest seed ranges, "A..B" (both included) or "A", as every command that plays several
// episodes takes them (--seeds, --stats-seeds, --corpus-seeds, --verify-seeds).
#include <cstdint>
#include <string>

namespace tpgx {

struct SeedRange {
  std::uint64_t first = 0, last = 99;
  std::uint64_t count() const { return last - first + 1; }
};

// Throws tpgx::ConfigError naming `what` (e.g. "--seeds") on a malformed or empty range.
SeedRange parse_seed_range(const std::string& text, const std::string& what);

}  // namespace tpgx
