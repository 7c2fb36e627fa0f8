#include "core/util/seed_range.hpp"

#include "core/util/json_config.hpp"

namespace tpgx {

SeedRange parse_seed_range(const std::string& text, const std::string& what) {
  auto parse = [&](const std::string& s) -> std::uint64_t {
    // 19 digits always fit in 64 bits; longer numbers are refused rather than wrapped.
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 19)
      throw ConfigError(what + ": expected A..B or A with non-negative integers, found '" + text +
                        "'");
    return std::stoull(s);
  };
  SeedRange r;
  const std::size_t dots = text.find("..");
  if (dots == std::string::npos) {
    r.first = r.last = parse(text);
  } else {
    r.first = parse(text.substr(0, dots));
    r.last = parse(text.substr(dots + 2));
  }
  if (r.last < r.first) throw ConfigError(what + ": the range '" + text + "' is empty (B < A)");
  return r;
}

}  // namespace tpgx
