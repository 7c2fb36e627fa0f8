#pragma once
// Helpers of the evolution operator tests: observed frequencies against exact probabilities
// computed in the test, with a tolerance the other rule set's probabilities cannot meet.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/tpg/agent.hpp"
#include "core/tpg/evolution/params.hpp"

namespace tpgx::tpg::testing {

// A category's count may be this many binomial standard deviations from its expectation (a
// false failure about once in 1.7 million categories).
inline constexpr double kSigmas = 5.0;

inline double binomial_sd(double p, double n) { return std::sqrt(p * (1 - p) / n); }

// Every category's frequency within kSigmas of its probability.
inline void expect_frequencies(const std::vector<long>& counts, const std::vector<double>& probs,
                               const std::string& what) {
  ASSERT_EQ(counts.size(), probs.size()) << what;
  double n = 0;
  for (long c : counts) n += static_cast<double>(c);
  ASSERT_GT(n, 0) << what;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const double freq = static_cast<double>(counts[k]) / n;
    // A category of probability 0 must never occur (tolerance for one count in 1e9 draws).
    const double tolerance = probs[k] > 0 ? kSigmas * binomial_sd(probs[k], n) : 1e-9;
    EXPECT_NEAR(freq, probs[k], tolerance)
        << what << ", category " << k << " (" << counts[k] << " of " << n << ")";
  }
}

// The other rule's probabilities miss this rule's by more than twice the tolerance in some
// category at n draws, so expect_frequencies would fail on the other rule: the test can tell the
// two rule sets apart.
inline void expect_distinguishable(const std::vector<double>& mine,
                                   const std::vector<double>& other, double n,
                                   const std::string& what) {
  double widest = 0;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const double sd = binomial_sd(std::max(mine[k], 1e-12), n);
    widest = std::max(widest, std::fabs(mine[k] - other[k]) / sd);
  }
  EXPECT_GT(widest, 2 * kSigmas) << what << ": the two rules are too close to tell apart";
}

// P(N = n) for a count N that is at least 1, continues past k with probability q(k) and stops at
// `cap`: q(k) = p^k for GEGELATI's running product, p for a constant probability.
inline std::vector<double> capped_run_lengths(double p, int cap, bool running_product) {
  std::vector<double> at_least(static_cast<std::size_t>(cap) + 2, 0.0);  // P(N >= k)
  at_least[1] = 1.0;
  for (int k = 1; k < cap; ++k)
    at_least[static_cast<std::size_t>(k) + 1] =
        at_least[static_cast<std::size_t>(k)] * (running_product ? std::pow(p, k) : p);
  std::vector<double> exactly(static_cast<std::size_t>(cap) + 1, 0.0);  // index = N
  for (int k = 1; k <= cap; ++k)
    exactly[static_cast<std::size_t>(k)] =
        at_least[static_cast<std::size_t>(k)] - at_least[static_cast<std::size_t>(k) + 1];
  return exactly;
}

// The study's program shape: 11 instructions, 16 registers, 5 constants, 72 beams, 2 actions.
inline Agent study_shape() {
  Agent a;
  a.nb_registers = 16;
  a.nb_constants = 5;
  a.observation_size = 72;
  return a;
}

inline TrainParams params_in(EvolutionMode mode) {
  TrainParams p;
  p.evolution = mode;
  p.nbRegisters = 16;
  p.nbProgramConstant = 5;
  p.prog.minConstValue = -20;
  p.prog.maxConstValue = 50;
  return p;
}

inline const char* mode_name(EvolutionMode mode) { return evolution_mode_name(mode); }

}  // namespace tpgx::tpg::testing
