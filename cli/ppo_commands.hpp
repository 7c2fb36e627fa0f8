#pragma once
// PPO behind the existing `train --algo ppo` and `eval` commands (cmd_train.cpp wires them in).
#include <cstdint>
#include <string>

#include "core/env/env_config.hpp"
#include "core/train/forest_task.hpp"

namespace tpgx::cli {

struct PpoTrainRequest {
  std::string env, config, output, checkpoint_dir;  // config empty: SB3 defaults
  std::string curve;  // learning curve CSV (core/train/learning_curve.hpp); empty: none
  std::uint64_t steps = 0, seed = 0;  // steps: total environment steps (required)
  int threads = 0;                    // 0: min(2, cores); PPO uses at most 2
  bool resume = false, json = false;
};

// Trains until `steps` environment steps (rounded up to whole rollouts, as SB3's learn()), with
// progress on stderr (steps, episodes, mean return, quick-eval accuracy, steps/s) and, with
// json, one JSON object per update on stdout. With checkpoint_dir, DIR/checkpoint.cbor is written
// after every update; SIGINT/SIGTERM stop after the next one (exit 130). Writes the model to
// output. Returns the exit code; throws tpgx::ConfigError for bad input.
int run_ppo_training(const PpoTrainRequest& request);

// True when the file starts as a PPO model file (its "format" field); cheap, never throws.
bool is_ppo_model_file(const std::string& path);

// The greedy policy of a PPO model file for `env` (whose beams and actions it must match). Throws
// tpgx::ConfigError naming file and field.
train::PolicyFactory ppo_policy_from_file(const std::string& path, const env::EnvConfig& env);

}  // namespace tpgx::cli
