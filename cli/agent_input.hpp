#pragma once
// Loading the AGENT argument of a command: a tpg-explain agent (.json) or a GEGELATI .dot file.
#include <string>

#include "core/tpg/agent.hpp"

namespace tpgx::cli {

// .dot files are imported (study's instruction set, 16 registers, 5 constants, 72 beams) and their
// actions labelled with the drone forest's labels; anything else is read as an agent JSON file.
// Throws tpgx::ConfigError naming the file and the problem.
tpg::Agent load_agent_argument(const std::string& path);

}  // namespace tpgx::cli
