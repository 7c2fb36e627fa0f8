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

tpg::Agent load_agent_for_observations(const std::string& path, std::size_t observation_size) {
  if (std::filesystem::path(path).extension() == ".dot") {
    tpg::GegelatiImportOptions options;
    options.observation_size = static_cast<int>(observation_size);
    tpg::Agent agent = tpg::import_gegelati_dot(path, options);
    for (auto& action : agent.actions) action.label.clear();
    return agent;
  }
  if (ppo::is_model_file(path))
    throw ConfigError(path + ": a PPO model; --observations explains TPG agents only");
  return tpg::load_agent(path);
}

}  // namespace tpgx::cli
