#include "cli/agent_input.hpp"

#include "core/train/agent_loading.hpp"

namespace tpgx::cli {

tpg::Agent load_agent_argument(const std::string& path) { return train::load_forest_agent(path); }

}  // namespace tpgx::cli
