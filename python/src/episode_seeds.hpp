#pragma once
// Which forest each reset plays. reset(seed=s) plays forest s; every later reset() without a seed
// plays the next forest of a stream derived from s, so a training loop that only calls reset()
// never repeats a forest, never meets another environment's stream, and never plays the
// evaluation seeds (the top bit is set, as the trainer's training seeds). An environment never
// seeded starts from s = 0.
#include <cstdint>
#include <optional>

#include "core/util/rng.hpp"

namespace tpgx::python {

class EpisodeSeeds {
 public:
  explicit EpisodeSeeds(std::uint64_t base = 0) : base_(base) {}

  // The forest seed of the episode a reset starts: `seed` when given, else the stream's next.
  std::uint64_t next(std::optional<std::uint64_t> seed) {
    if (seed) {
      base_ = *seed;
      episodes_ = 0;
    }
    const std::uint64_t forest =
        episodes_ == 0 ? base_ : (hash_seq({kStreamTag, base_, episodes_}) | kTopBit);
    ++episodes_;
    return forest;
  }

 private:
  static constexpr std::uint64_t kStreamTag = 0x7079746F6E656E76ULL;  // "pythonenv"
  static constexpr std::uint64_t kTopBit = 1ULL << 63;
  std::uint64_t base_;
  std::uint64_t episodes_ = 0;  // resets since base_ was set
};

}  // namespace tpgx::python
