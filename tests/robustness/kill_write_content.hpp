#pragma once
// The two contents kill_writer alternates between: distinct at every byte, so any mix or
// truncation of them is recognised.
#include <cstddef>
#include <string>

namespace tpgx::testing {

inline std::string kill_write_content(unsigned which, std::size_t bytes) {
  std::string s(bytes, '\0');
  for (std::size_t i = 0; i < bytes; ++i)
    s[i] = static_cast<char>(which == 0 ? 'a' + i % 26 : 'A' + i % 26);
  return s;
}

}  // namespace tpgx::testing
