#pragma once
// Generalised advantage estimation over a rollout, as SB3's RolloutBuffer.compute_returns_and_
// advantage: the chain is cut after every step that ended an episode (termination or
// truncation; a truncation's bootstrap is already in its reward), returns = advantages + values.
#include <cstdint>

namespace tpgx::ppo {

struct GaeInput {
  int n_envs = 0, n_steps = 0;
  // Env-major: the sample of environment e at step t is at e * n_steps + t.
  const double* rewards = nullptr;      // with gamma * V(terminal obs) added at truncations
  const double* values = nullptr;       // V(s_t) at collection time
  const std::uint8_t* done = nullptr;   // 1 when step t ended the episode (terminated or truncated)
  const double* last_values = nullptr;  // V of each environment's observation after the rollout
};

// Writes advantages and returns (n_envs * n_steps each, same layout).
void compute_gae(const GaeInput& in, double gamma, double lambda, double* advantages,
                 double* returns);

}  // namespace tpgx::ppo
