#include "core/forest/random_rollout.hpp"

namespace tpgx::forest {

RandomRollout::RandomRollout(const ForestConfig& config, std::uint64_t seed)
    : env_(config), actions_(hash_seq({seed, 0x61637469ULL /* "acti" */})), first_seed_(seed) {
  env_.reset(seed);
}

void RandomRollout::run(std::uint64_t steps) {
  const auto nb_actions = static_cast<std::uint64_t>(env_.config().nb_actions);
  for (std::uint64_t k = 0; k < steps; ++k) {
    if (env_.step(static_cast<int>(actions_.below(nb_actions))) != Outcome::Running) {
      ++episodes_;
      env_.reset(first_seed_ + episodes_);
    }
  }
  steps_ += steps;
}

}  // namespace tpgx::forest
