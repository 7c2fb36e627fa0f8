#pragma once
// PPO hyper-parameters: Stable-Baselines3 2.x defaults (spec/ppo.md), each overridable from JSON.
// An immutable plain value, as ForestConfig. See docs/ppo.md for the file format.
#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace tpgx::ppo {

enum class Activation { Relu, Tanh };
// What the networks read: LiDAR distance / range (our default) or metres (what the study fed).
enum class ObservationScale { Normalised, Metres };

struct PpoConfig {
  int version = 1;
  double learning_rate = 3e-4;  // constant, as SB3's default schedule
  int n_steps = 2048;           // per environment and rollout
  int n_envs = 16;
  int batch_size = 64;
  int n_epochs = 10;
  double gamma = 0.99, gae_lambda = 0.95;
  double clip_range = 0.2;
  bool normalize_advantage = true;
  double ent_coef = 0.0, vf_coef = 0.5;
  double max_grad_norm = 0.5;  // global L2 norm over both networks
  double adam_beta1 = 0.9, adam_beta2 = 0.999, adam_eps = 1e-5;
  std::vector<int> pi_layers{64, 64}, vf_layers{64, 64};  // hidden widths (SB3 net_arch)
  Activation activation = Activation::Relu;               // the study's; SB3's default is tanh
  ObservationScale observation = ObservationScale::Normalised;
  // Progress only (not SB3): a greedy evaluation on seeds 0..eval_episodes-1 every eval_every
  // updates (0 turns it off). It never feeds back into training.
  int eval_episodes = 10, eval_every = 10;

  int rollout_size() const { return n_steps * n_envs; }
  bool operator==(const PpoConfig&) const = default;
};

const char* activation_name(Activation activation);
const char* observation_scale_name(ObservationScale scale);

// Reads and validates a config; `origin` prefixes every error. Absent fields keep their default.
// Throws tpgx::ConfigError naming origin and field for a wrong type, range or unknown key.
PpoConfig ppo_config_from_json(const nlohmann::json& json, const std::string& origin);
PpoConfig load_ppo_config(const std::filesystem::path& path);
// Every field, so that ppo_config_from_json(ppo_config_to_json(c)) == c.
nlohmann::json ppo_config_to_json(const PpoConfig& config);

}  // namespace tpgx::ppo
