#include "explain/episode.hpp"

#include "core/util/json_config.hpp"

namespace tpgx::explain {

tpg::VertexRef root_vertex(const tpg::Agent& agent, std::uint32_t root) {
  if (root >= agent.roots.size())
    throw ConfigError("root " + std::to_string(root) + " does not exist: the agent has " +
                      std::to_string(agent.roots.size()) + " root(s), 0 to " +
                      std::to_string(agent.roots.size() - 1));
  return agent.roots[root];
}

void check_agent_fits(const tpg::Agent& agent, const env::EnvConfig& config) {
  if (agent.observation_size != config.observation_size())
    throw ConfigError("the agent reads " + std::to_string(agent.observation_size) +
                      " inputs but the environment has " + config.observation_description());
  for (std::size_t v = 0; v < agent.actions.size(); ++v) {
    const int id = agent.actions[v].id;
    if (id < 0 || id >= config.nb_actions())
      throw ConfigError("action vertex " + std::to_string(v) + " has action id " +
                        std::to_string(id) + " but the environment has " +
                        std::to_string(config.nb_actions()) + " actions (nb_actions)");
  }
}

std::string action_vertex_label(const tpg::Agent& agent, const env::EnvConfig& config,
                                std::uint32_t vertex) {
  const tpg::ActionVertex& action = agent.actions.at(vertex);
  if (!action.label.empty()) return action.label;
  return config.action_label(action.id);
}

std::string vertex_name(tpg::VertexRef vertex) {
  std::string name(1, vertex.is_team() ? 'T' : 'A');  // (not "T" + ...: GCC 12 -Wrestrict)
  name += std::to_string(vertex.index);
  return name;
}

}  // namespace tpgx::explain
