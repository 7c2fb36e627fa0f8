#pragma once
// Sound bounds of a program's bid over the whole observation box [0, 1]^n by interval
// arithmetic, NaN-aware: for every observation in the box the bid the engine computes lies in
// [lo, hi] or is NaN, and NaN is possible only when may_nan is set. Used by exact pruning.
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

// Applies one instruction to intervals (exactly, bit for bit, when both are single values).
BidInterval apply_interval(tpg::Opcode op, const BidInterval& a, const BidInterval& b);

// Bounds of `program`'s bid when every observation value lies in [obs_lo, obs_hi].
BidInterval program_bid_bounds(const tpg::Agent& agent, const tpg::Program& program,
                               double obs_lo = 0.0, double obs_hi = 1.0);

}  // namespace tpgx::explain
