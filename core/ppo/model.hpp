#pragma once
// A trained PPO agent: its config, the policy and value networks (float32), and where it came
// from. The file is versioned JSON ("format": "tpg-explain-ppo-model"); see docs/ppo.md.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/env/env_config.hpp"
#include "core/ppo/config.hpp"
#include "core/ppo/mlp.hpp"
#include "core/train/forest_task.hpp"
#include "core/util/json_reader.hpp"

namespace tpgx::ppo {

inline constexpr const char* kModelFormat = "tpg-explain-ppo-model";
inline constexpr int kModelVersion = 1;

struct PpoModel {
  PpoConfig config;
  env::EnvConfig env;      // the training environment (provenance): a forest or a corridor
  std::uint64_t seed = 0;  // run seed
  std::uint64_t steps_trained = 0;
  long updates = 0;
  std::string commit;  // source commit of the training binary (provenance; empty: not recorded)
  Mlp<float> policy, value;

  // Networks of the config's shape for `env`, orthogonally initialised from `seed` (SB3 gains:
  // sqrt(2) hidden, 0.01 policy output, 1 value output).
  PpoModel(const PpoConfig& config, const env::EnvConfig& env, std::uint64_t seed);
  // What the networks read per reading given as distance / range.
  double observation_scale() const;
};

// The network input of an observation (distance / range) for a model's observation_scale().
inline void network_input(const double* observation, int n, double scale, float* out) {
  for (int i = 0; i < n; ++i) out[i] = static_cast<float>(observation[i] * scale);
}

// Exact: every float parameter as the shortest decimal that reads back to the same float, so
// save -> load -> save gives identical bytes.
nlohmann::ordered_json model_to_json(const PpoModel& model);
// Throws tpgx::ConfigError naming origin and field.
PpoModel model_from_json(const nlohmann::json& json, const std::string& origin);
void save_model(const PpoModel& model, const std::filesystem::path& path);  // atomic
PpoModel load_model(const std::filesystem::path& path);

// Reads the start of the file for its "format" field; false for anything else (TPG agents too).
bool is_model_file(const std::filesystem::path& path);

// Greedy (argmax) decisions of the policy network; one network copy per policy made.
train::PolicyFactory greedy_policy(const PpoModel& model);

// A network's JSON: {"sizes": [...], "activation": "...", "layers": [{"weights": [[row]...],
// "bias": [...]}...]} (weights row-major: one row per output unit).
nlohmann::ordered_json mlp_to_json(const Mlp<float>& net);
// Fills `net` (whose sizes and activation must match) from the network at `in`.
void mlp_from_json(const JsonReader& in, Mlp<float>& net);

}  // namespace tpgx::ppo
