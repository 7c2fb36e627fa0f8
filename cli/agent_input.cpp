#include "cli/agent_input.hpp"

#include "core/ppo/model.hpp"
#include "core/train/agent_loading.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::cli {

tpg::Agent load_agent_argument(const std::string& path) {
  if (ppo::is_model_file(path))
    throw ConfigError(path + ": a PPO model (format \"" + ppo::kModelFormat +
                      "\"); this command takes TPG agents only. PPO models work with eval "
                      "(and train --algo ppo); docs/ppo.md");
  return train::load_forest_agent(path);
}

}  // namespace tpgx::cli
