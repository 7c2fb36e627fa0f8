#include "explain/interval_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/tpg/program_analysis.hpp"

namespace tpgx::explain {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

BidInterval nan_only() { return {kInf, -kInf, true}; }
BidInterval whole(bool may_nan) { return {-kInf, kInf, may_nan}; }
bool single(const BidInterval& a) { return a.lo == a.hi && !a.may_nan; }
bool contains_zero(const BidInterval& a) { return a.has_value() && a.lo <= 0 && a.hi >= 0; }
bool has_infinite_end(const BidInterval& a) {
  return a.has_value() && (std::isinf(a.lo) || std::isinf(a.hi));
}

// libm results need not be exactly monotone at the last bit: widen by one ulp each side.
BidInterval widened(double lo, double hi, bool may_nan) {
  return {std::nextafter(lo, -kInf), std::nextafter(hi, kInf), may_nan};
}

// Min and max over the four corner results of a binary operation; NaN corners only set may_nan.
template <class F>
BidInterval corners(const BidInterval& a, const BidInterval& b, F f, bool may_nan) {
  double lo = kInf, hi = -kInf;
  for (double x : {a.lo, a.hi})
    for (double y : {b.lo, b.hi}) {
      const double r = f(x, y);
      if (std::isnan(r)) {
        may_nan = true;
        continue;
      }
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
  return {lo, hi, may_nan};
}

BidInterval monotone_unary(double (*f)(double), const BidInterval& a) {
  if (!a.has_value()) return nan_only();
  return widened(f(a.lo), f(a.hi), a.may_nan);
}

// cos and sin stay in [-1, 1]; tan takes any value. Infinite inputs give NaN.
BidInterval periodic(const BidInterval& a, bool is_tan) {
  if (!a.has_value()) return nan_only();
  const bool nan = a.may_nan || has_infinite_end(a);  // f(+-inf) = NaN
  return is_tan ? whole(nan) : BidInterval{-1.0, 1.0, nan};
}
}  // namespace

double BidInterval::ranked_lo() const { return may_nan || !has_value() ? -kInf : lo; }
double BidInterval::ranked_hi() const { return has_value() ? hi : -kInf; }

BidInterval apply_interval(tpg::Opcode op, const BidInterval& a, const BidInterval& b) {
  using tpg::Opcode;
  const int arity = tpg::opcode_arity(op);
  // Single values: compute exactly as the engine does.
  if (single(a) && (arity == 1 || single(b))) {
    const double r = tpg::apply_opcode(op, a.lo, b.lo);
    return std::isnan(r) ? nan_only() : BidInterval{r, r, false};
  }
  if (arity == 2 && (!a.has_value() || !b.has_value())) {
    // One side is NaN only.
    if (op == Opcode::max && a.has_value()) return {a.lo, a.hi, a.may_nan};  // max(a, NaN) = a
    return nan_only();
  }
  const bool nan_in = a.may_nan || (arity == 2 && b.may_nan);
  switch (op) {
    case Opcode::add:
      return corners(
          a, b, [](double x, double y) { return x + y; }, nan_in);
    case Opcode::minus:
      return corners(
          a, b, [](double x, double y) { return x - y; }, nan_in);
    case Opcode::mult: {
      const bool zero_times_inf =
          (contains_zero(a) && has_infinite_end(b)) || (contains_zero(b) && has_infinite_end(a));
      BidInterval r = corners(
          a, b, [](double x, double y) { return x * y; }, nan_in || zero_times_inf);
      // A zero inside one operand with an infinite end on the other: 0 and both signs possible.
      if (zero_times_inf) r = {std::min(r.lo, 0.0), std::max(r.hi, 0.0), true};
      if (contains_zero(a) || contains_zero(b))
        r = {std::min(r.lo, 0.0), std::max(r.hi, 0.0), r.may_nan};
      return r;
    }
    case Opcode::div: {
      if (contains_zero(b)) return whole(true);  // x/+-0 = +-inf, 0/0 = NaN
      const bool inf_over_inf = has_infinite_end(a) && has_infinite_end(b);
      BidInterval r = corners(
          a, b, [](double x, double y) { return x / y; }, nan_in || inf_over_inf);
      if (contains_zero(a)) r = {std::min(r.lo, 0.0), std::max(r.hi, 0.0), r.may_nan};
      if (inf_over_inf) r = whole(true);
      return r;
    }
    case Opcode::max: {
      // (a < b) ? b : a. A NaN b returns a, a NaN a returns a (NaN).
      const double lo = b.may_nan ? a.lo : std::max(a.lo, b.lo);
      return {lo, std::max(a.hi, b.hi), a.may_nan};
    }
    case Opcode::exp:
      return monotone_unary(static_cast<double (*)(double)>(std::exp), a);
    case Opcode::ln: {
      if (a.hi < 0) return nan_only();
      BidInterval r = widened(std::log(std::max(a.lo, 0.0)), std::log(a.hi), a.may_nan || a.lo < 0);
      if (a.lo <= 0) r.lo = -kInf;  // log(+-0) = -inf exactly
      return r;
    }
    case Opcode::cos:
      return periodic(a, false);
    case Opcode::sin:
      return periodic(a, false);
    case Opcode::tan:
      return periodic(a, true);
    case Opcode::relu: {
      // (a > 0) ? a : 0: NaN gives 0.
      if (!a.has_value()) return {0.0, 0.0, false};
      return {(a.lo > 0 && !a.may_nan) ? a.lo : 0.0, std::max(a.hi, 0.0), false};
    }
    case Opcode::count:
      break;
  }
  return whole(true);
}

BidInterval program_bid_bounds(const tpg::Agent& agent, const tpg::Program& program, double obs_lo,
                               double obs_hi) {
  const tpg::ProgramAnalysis analysis = tpg::analyse_program(agent, program);
  const std::vector<tpg::Opcode> ops = tpg::instruction_opcodes(agent);
  std::vector<BidInterval> reg(static_cast<std::size_t>(agent.nb_registers),
                               BidInterval{0, 0, false});
  auto operand = [&](const tpg::Operand& o) -> BidInterval {
    switch (o.source) {
      case tpg::kRegisters:
        return reg[o.location % agent.nb_registers];
      case tpg::kConstants: {
        const double c = program.constants[o.location % agent.nb_constants];
        return std::isnan(c) ? nan_only() : BidInterval{c, c, false};
      }
      default:
        return {obs_lo, obs_hi, false};
    }
  };
  for (std::size_t l = 0; l < program.lines.size(); ++l) {
    if (!analysis.effective[l]) continue;
    const tpg::Line& line = program.lines[l];
    const tpg::Opcode op = ops[line.instruction];
    const BidInterval a = operand(line.operands[0]);
    const BidInterval b = tpg::opcode_arity(op) > 1 ? operand(line.operands[1]) : a;
    reg[line.destination] = apply_interval(op, a, b);
  }
  return reg[0];
}

}  // namespace tpgx::explain
