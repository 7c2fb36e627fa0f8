#include "cli/agent_input.hpp"

#include <filesystem>

#include "core/forest/actions.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/gegelati_dot.hpp"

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
  return tpg::load_agent(path);
}

}  // namespace tpgx::cli
