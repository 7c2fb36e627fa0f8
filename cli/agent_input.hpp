#pragma once
// Loading the AGENT argument of a command: a tpg-explain agent (.json) or a GEGELATI .dot file.
#include <string>

#include "core/tpg/agent.hpp"

namespace tpgx::cli {

// train::load_forest_agent (core/train/agent_loading.hpp): a .dot file is imported and its actions
// labelled with the forest's labels; anything else is read as an agent JSON file.
// Throws tpgx::ConfigError naming the file and the problem.
tpg::Agent load_agent_argument(const std::string& path);

}  // namespace tpgx::cli
