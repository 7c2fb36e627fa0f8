#pragma once
// Loading the AGENT argument of a command: a tpg-explain agent (.json) or a GEGELATI .dot file.
#include <cstddef>
#include <string>

#include "core/tpg/agent.hpp"

namespace tpgx::cli {

// train::load_forest_agent (core/train/agent_loading.hpp): a .dot file is imported and its actions
// labelled with the forest's labels; anything else is read as an agent JSON file.
// Throws tpgx::ConfigError naming the file and the problem.
tpg::Agent load_agent_argument(const std::string& path);

// The AGENT of a command on recorded observations of any environment (`why --observations`,
// `report --observations`): a .dot file is imported with `observation_size` inputs and its
// actions stay unlabelled ("action 27": nothing says they are the forest's); a JSON agent is read
// as it is. PPO models are refused.
tpg::Agent load_agent_for_observations(const std::string& path, std::size_t observation_size);

}  // namespace tpgx::cli
