#pragma once
// Traces of a PPO model's episodes (the other side of the study), in the same EpisodeTrace as a
// TPG agent's: the UAV state, the observation, the float32 logits the greedy policy acted on, the
// action, the rewards. No path: a network has no teams or programs. `trace --verify` replays them.
#include <cstdint>
#include <string>

#include "core/env/env_config.hpp"
#include "core/ppo/model.hpp"
#include "explain/trace.hpp"

namespace tpgx::explain {

// SHA-256 of the model's canonical JSON (ppo::model_to_json): what a PPO trace's agent_hash holds.
std::string ppo_model_hash(const ppo::PpoModel& model);

// Plays the episode of `seed` with the model's greedy (argmax) policy and records every step.
// Throws tpgx::ConfigError when the model does not fit the environment (inputs, actions).
EpisodeTrace trace_ppo_episode(const ppo::PpoModel& model, const env::EnvConfig& config,
                               std::uint64_t seed);

}  // namespace tpgx::explain
