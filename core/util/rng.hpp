#pragma once
// Deterministic random streams. Every consumer (an environment, a (generation, root, iteration)
// evaluation, a mutation) owns its own generator derived by hashing explicit integers, so results
// never depend on thread scheduling or on how many other streams were used before.
#include <cstdint>
#include <initializer_list>
#include <limits>

namespace tpgx {

// SplitMix64 finaliser: a strong 64-bit mixing function (also used to seed Xoshiro).
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Order-sensitive hash of a list of integers: hash_seq({a, b}) != hash_seq({b, a}).
constexpr std::uint64_t hash_seq(std::initializer_list<std::uint64_t> values) {
  std::uint64_t h = 0x243F6A8885A308D3ULL;
  for (std::uint64_t v : values) h = mix64(h ^ mix64(v + 0x632BE59BD9B4E019ULL));
  return h;
}

// xoshiro256** by Blackman and Vigna: small state, fast, good statistical quality.
class Rng {
 public:
  using result_type = std::uint64_t;
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& w : s_) {
      x += 0x9E3779B97F4A7C15ULL;
      w = mix64(x);
    }
  }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform double in [0, 1) with 53 random bits; identical on every platform.
  double uniform01() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }
  // Uniform double in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  // Uniform integer in [0, n) (n > 0), unbiased by rejection.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = max() - max() % n;
    std::uint64_t x;
    do x = (*this)();
    while (x >= limit);
    return x % n;
  }
  // True with probability p.
  bool chance(double p) { return uniform01() < p; }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace tpgx
