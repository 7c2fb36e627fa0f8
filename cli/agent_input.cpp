#include "cli/agent_input.hpp"

#include <filesystem>

#include "core/forest/actions.hpp"
#include "core/forest/config.hpp"
#include "core/ppo/model.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::cli {

tpg::Agent load_agent_argument(const std::string& path) {
  if (std::filesystem::path(path).extension() == ".dot") {
    tpg::Agent agent = tpg::import_gegelati_dot(path);
    const forest::ForestConfig config;  // the study's forest: 40 labelled actions
    for (auto& action : agent.actions)
      if (action.id >= 0 && action.id < config.nb_actions)
        action.label = forest::action_label(config, action.id);
    return agent;
  }
  if (ppo::is_model_file(path))
    throw ConfigError(path + ": a PPO model (format \"" + ppo::kModelFormat +
                      "\"); this command takes TPG agents only. PPO models work with eval "
                      "(and train --algo ppo); docs/ppo.md");
  return tpg::load_agent(path);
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
