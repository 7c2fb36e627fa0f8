#include "core/ppo/gae.hpp"

#include <cstddef>

namespace tpgx::ppo {

void compute_gae(const GaeInput& in, double gamma, double lambda, double* adv, double* ret) {
  for (int e = 0; e < in.n_envs; ++e) {
    const std::size_t base = static_cast<std::size_t>(e) * in.n_steps;
    double next_value = in.last_values[e], running = 0;
    for (int t = in.n_steps - 1; t >= 0; --t) {
      const std::size_t i = base + static_cast<std::size_t>(t);
      const double live = in.done[i] ? 0.0 : 1.0;
      const double delta = in.rewards[i] + gamma * next_value * live - in.values[i];
      running = delta + gamma * lambda * live * running;
      adv[i] = running;
      ret[i] = running + in.values[i];
      next_value = in.values[i];
    }
  }
}

}  // namespace tpgx::ppo
