#pragma once
// The simulator's speed workload, shared by `tpg-explain bench sim` and bench_forest: uniformly
// random actions, and at each episode end a reset to the next forest seed.
#include <cstdint>

#include "core/forest/env.hpp"
#include "core/util/rng.hpp"

namespace tpgx::forest {

class RandomRollout {
 public:
  // Forests seed, seed + 1, ...; actions from their own stream derived from `seed`.
  RandomRollout(const ForestConfig& config, std::uint64_t seed);

  // Runs `steps` more steps.
  void run(std::uint64_t steps);

  std::uint64_t steps() const { return steps_; }
  std::uint64_t episodes() const { return episodes_; }  // episodes ended so far
  const ForestEnv& env() const { return env_; }

 private:
  ForestEnv env_;
  Rng actions_;
  std::uint64_t first_seed_;
  std::uint64_t steps_ = 0, episodes_ = 0;
};

}  // namespace tpgx::forest
