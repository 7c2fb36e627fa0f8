#pragma once
// Loading the AGENT argument of a command: a tpg-explain agent (.json) or a GEGELATI .dot file.
#include <cstddef>
#include <string>

#include "core/env/env_config.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent.hpp"
#include "core/train/forest_task.hpp"
#include "explain/trace.hpp"

namespace tpgx::cli {

// train::load_forest_agent (core/train/agent_loading.hpp): a .dot file is imported and its actions
// labelled with the forest's labels; anything else is read as an agent JSON file.
// Throws tpgx::ConfigError naming the file and the problem.
tpg::Agent load_agent_argument(const std::string& path);

// The trace's agent (load_agent_argument), its hash checked against the trace's: a different
// agent is a tpgx::ConfigError naming both hashes.
tpg::Agent load_trace_agent(const std::string& path, const explain::EpisodeTrace& trace);

// Short, readable numbers for text reports (files keep every digit): 6 significant digits.
std::string short_number(double value);

// The policy an evaluation runs for AGENT: a PPO model file (greedy), or a TPG agent's root
// `root`. Throws tpgx::ConfigError when the agent does not fit `env` (named `env_name`) or the root
// does not exist.
train::PolicyFactory policy_argument(const std::string& path, const env::EnvConfig& env,
                                     const std::string& env_name, int root = 0);

// The AGENT of a command on recorded observations of any environment (`why --observations`,
// `report --observations`): a .dot file is imported with `observation_size` inputs and its
// actions stay unlabelled ("action 27": nothing says they are the forest's); a JSON agent is read
// as it is. PPO models are refused.
tpg::Agent load_agent_for_observations(const std::string& path, std::size_t observation_size);

}  // namespace tpgx::cli
