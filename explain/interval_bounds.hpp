#pragma once
// Sound bounds of a program's bid over the whole observation box [0, 1]^n by interval
// arithmetic, NaN-aware: for every observation in the box the bid the engine computes lies in
// [lo, hi] or is NaN, and NaN is possible only when may_nan is set. Used by exact pruning (the
// box [0, 1]^n) and by certified robustness (a box per beam around one observation).
#include <cstdint>
#include <vector>

#include "core/tpg/agent.hpp"

namespace tpgx::explain {

struct BidInterval {
  double lo = 0, hi = 0;  // the non-NaN values lie in [lo, hi]; lo > hi: no non-NaN value
  bool may_nan = false;
  bool has_value() const { return lo <= hi; }
  // Bounds of the ranked bid (NaN ranks as -inf).
  double ranked_lo() const;
  double ranked_hi() const;
};

// How cos, sin and tan of an interval are bounded: kCoarse gives [-1, 1] (tan: anything), which
// is all that matters over the whole box [0, 1]^n (exact pruning); kTight follows the function
// between its critical points, which small boxes around one observation need (robustness).
enum class PeriodicBounds : std::uint8_t { kCoarse, kTight };

// Applies one instruction to intervals (exactly, bit for bit, when both are single values).
BidInterval apply_interval(tpg::Opcode op, const BidInterval& a, const BidInterval& b,
                           PeriodicBounds periodic = PeriodicBounds::kCoarse);

// A program's effective lines prepared once (intron analysis, opcodes, operands resolved), so
// that its bounds over many boxes cost only the interval arithmetic.
class ProgramBounds {
 public:
  ProgramBounds(const tpg::Agent& agent, const tpg::Program& program,
                PeriodicBounds periodic = PeriodicBounds::kCoarse);
  // Bounds of the bid when observation value i lies in [obs_lo[i], obs_hi[i]] (observation_size
  // values each). `registers` is scratch space (resized to the agent's nb_registers).
  BidInterval operator()(const double* obs_lo, const double* obs_hi,
                         std::vector<BidInterval>& registers) const;
  // Bounds when every observation value lies in [lo, hi].
  BidInterval uniform(double lo, double hi) const;

 private:
  struct Operand {
    std::uint8_t source;  // tpg::Source
    std::uint32_t index;  // register, beam, or into constants_
  };
  struct Line {
    tpg::Opcode op;
    std::uint8_t destination;
    Operand a, b;  // b == a for unary instructions
  };
  std::vector<Line> lines_;
  std::vector<double> constants_;
  int nb_registers_ = 0;
  std::size_t observation_size_ = 0;
  PeriodicBounds periodic_ = PeriodicBounds::kCoarse;
};

// Bounds of `program`'s bid when every observation value lies in [obs_lo, obs_hi].
BidInterval program_bid_bounds(const tpg::Agent& agent, const tpg::Program& program,
                               double obs_lo = 0.0, double obs_hi = 1.0);

}  // namespace tpgx::explain
