#include "core/ppo/config.hpp"

#include <nlohmann/json.hpp>

#include "core/util/json_config.hpp"

namespace tpgx::ppo {
namespace {

template <class E>
E read_choice(JsonFields& f, const char* key, E current,
              std::initializer_list<std::pair<const char*, E>> names) {
  std::string text;
  for (const auto& [name, value] : names)
    if (value == current) text = name;
  f.read(key, text);
  std::string known;
  for (const auto& [name, value] : names) {
    if (text == name) return value;
    known += (known.empty() ? "'" : ", '") + std::string(name) + "'";
  }
  f.fail(key, "'" + text + "' is not one of " + known);
}

}  // namespace

const char* activation_name(Activation a) { return a == Activation::Relu ? "relu" : "tanh"; }
const char* observation_scale_name(ObservationScale s) {
  return s == ObservationScale::Normalised ? "normalised" : "metres";
}

PpoConfig ppo_config_from_json(const nlohmann::json& json, const std::string& origin) {
  PpoConfig c;
  JsonFields f(json, origin);
  // net_arch {"pi": [..], "vf": [..]}: 1 to 8 hidden layers of 1 to 4096 units.
  JsonFields arch = f.object("net_arch");
  arch.read("pi", c.pi_layers, 1, 8, 1, 4096);
  arch.read("vf", c.vf_layers, 1, 8, 1, 4096);
  arch.reject_unknown();
  f.read("version", c.version, 1, 1);
  f.read("learning_rate", c.learning_rate, 0, 1);
  f.read("n_steps", c.n_steps, 1, 1 << 20);
  f.read("n_envs", c.n_envs, 1, 1024);
  f.read("batch_size", c.batch_size, 1, 1 << 20);
  f.read("n_epochs", c.n_epochs, 1, 1000);
  f.read("gamma", c.gamma, 0, 1);
  f.read("gae_lambda", c.gae_lambda, 0, 1);
  f.read("clip_range", c.clip_range, 0, 10);
  f.read("normalize_advantage", c.normalize_advantage);
  f.read("ent_coef", c.ent_coef, 0, 100);
  f.read("vf_coef", c.vf_coef, 0, 100);
  f.read("max_grad_norm", c.max_grad_norm, 1e-12, 1e12);
  f.read("adam_beta1", c.adam_beta1, 0, 0.999999);
  f.read("adam_beta2", c.adam_beta2, 0, 0.999999999);
  f.read("adam_eps", c.adam_eps, 1e-300, 1);
  c.activation = read_choice(f, "activation", c.activation,
                             {{"relu", Activation::Relu}, {"tanh", Activation::Tanh}});
  c.observation = read_choice(
      f, "observation", c.observation,
      {{"normalised", ObservationScale::Normalised}, {"metres", ObservationScale::Metres}});
  f.read("eval_episodes", c.eval_episodes, 1, 100000);
  f.read("eval_every", c.eval_every, 0, 1 << 20);
  f.reject_unknown();
  if (static_cast<long long>(c.n_steps) * c.n_envs > (1 << 24))
    throw ConfigError(origin + ": field 'n_steps': n_steps * n_envs = " +
                      std::to_string(static_cast<long long>(c.n_steps) * c.n_envs) +
                      " exceeds 16777216 samples");
  if (c.batch_size > c.rollout_size())
    throw ConfigError(
        origin + ": field 'batch_size': " + std::to_string(c.batch_size) +
        " exceeds the rollout of n_steps * n_envs = " + std::to_string(c.rollout_size()));
  return c;
}

PpoConfig load_ppo_config(const std::filesystem::path& path) {
  return ppo_config_from_json(load_json_file(path), path.string());
}

nlohmann::json ppo_config_to_json(const PpoConfig& c) {
  return {{"version", c.version},
          {"learning_rate", c.learning_rate},
          {"n_steps", c.n_steps},
          {"n_envs", c.n_envs},
          {"batch_size", c.batch_size},
          {"n_epochs", c.n_epochs},
          {"gamma", c.gamma},
          {"gae_lambda", c.gae_lambda},
          {"clip_range", c.clip_range},
          {"normalize_advantage", c.normalize_advantage},
          {"ent_coef", c.ent_coef},
          {"vf_coef", c.vf_coef},
          {"max_grad_norm", c.max_grad_norm},
          {"adam_beta1", c.adam_beta1},
          {"adam_beta2", c.adam_beta2},
          {"adam_eps", c.adam_eps},
          {"net_arch", {{"pi", c.pi_layers}, {"vf", c.vf_layers}}},
          {"activation", activation_name(c.activation)},
          {"observation", observation_scale_name(c.observation)},
          {"eval_episodes", c.eval_episodes},
          {"eval_every", c.eval_every}};
}

}  // namespace tpgx::ppo
