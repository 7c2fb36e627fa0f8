#pragma once
// An output (-o) that names one of the command's own inputs would replace what it reads: refused
// as bad input (exit status 2) before any work, whatever spelling reaches the same file.
#include <filesystem>
#include <initializer_list>
#include <string>

#include "core/util/json_config.hpp"

namespace tpgx::cli {

inline void refuse_output_over_input(const std::string& output,
                                     std::initializer_list<std::string> inputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (output.empty() || !fs::exists(output, ec)) return;
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    if (fs::equivalent(output, input, ec))
      throw ConfigError(output + ": -o: it is the input " + input +
                        ": refusing to overwrite it (write elsewhere)");
  }
}

}  // namespace tpgx::cli
