#include "core/train/agent_loading.hpp"

#include "core/forest/actions.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/gegelati_dot.hpp"

namespace tpgx::train {

tpg::Agent import_gegelati_forest_agent(const std::filesystem::path& path) {
  tpg::Agent agent = tpg::import_gegelati_dot(path);
  const forest::ForestConfig config;  // the study's forest: 40 labelled actions
  for (auto& action : agent.actions)
    if (action.id >= 0 && action.id < config.nb_actions)
      action.label = forest::action_label(config, action.id);
  return agent;
}

tpg::Agent load_forest_agent(const std::filesystem::path& path) {
  if (path.extension() == ".dot") return import_gegelati_forest_agent(path);
  return tpg::load_agent(path);
}

}  // namespace tpgx::train
