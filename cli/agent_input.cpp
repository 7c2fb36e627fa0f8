#include "cli/agent_input.hpp"

#include <cstdio>
#include <filesystem>

#include "cli/ppo_commands.hpp"
#include "core/forest/config.hpp"
#include "core/ppo/model.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/train/agent_loading.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::cli {

tpg::Agent load_agent_argument(const std::string& path) {
  if (ppo::is_model_file(path))
    throw ConfigError(
        path + ": a PPO model (format \"" + ppo::kModelFormat +
        "\"); this command takes TPG agents only. PPO models work with train --algo ppo, "
        "eval, trace, why and report; docs/ppo.md");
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

tpg::Agent load_trace_agent(const std::string& path, const explain::EpisodeTrace& trace) {
  tpg::Agent agent = load_agent_argument(path);
  const std::string hash = tpg::agent_hash(agent);
  if (hash != trace.agent_hash)
    throw ConfigError(path + ": agent hash " + hash + " is not the trace's (" + trace.agent_hash +
                      ")");
  return agent;
}

std::string short_number(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

train::PolicyFactory policy_argument(const std::string& path, const env::EnvConfig& env,
                                     const std::string& env_name, int root) {
  if (is_ppo_model_file(path)) return ppo_policy_from_file(path, env);
  const tpg::Agent agent = load_agent_argument(path);
  if (agent.observation_size != env.observation_size())
    throw tpgx::ConfigError(path + ": the agent reads " + std::to_string(agent.observation_size) +
                            " values but " + env_name + " has " +
                            std::to_string(env.observation_size()) + " beams");
  if (root < 0 || static_cast<std::size_t>(root) >= agent.roots.size())
    throw tpgx::ConfigError("--root: " + std::to_string(root) + " does not exist");
  return train::agent_policy(agent, static_cast<std::size_t>(root));
}

}  // namespace tpgx::cli
