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

double widened_by(double v, int ulps, double toward) {
  for (int i = 0; i < ulps; ++i) v = std::nextafter(v, toward);
  return v;
}

// cos, sin or tan over [a.lo, a.hi], following the function between its critical points (the
// extrema of cos and sin, the poles of tan, at offset + k pi). Between two of them the function
// is monotone, so its values lie between those at the ends; libm is within an ulp of the true
// function (glibc), so the ends are widened by 4 ulps. A critical point within a relative 1e-9
// of the interval counts as inside (computing offset + k pi rounds), and arguments beyond 1e6
// or intervals wider than 6 get the coarse bounds.
BidInterval tight_periodic(tpg::Opcode op, const BidInterval& a) {
  const bool is_tan = op == tpg::Opcode::tan;
  if (!a.has_value() || has_infinite_end(a) || std::abs(a.lo) > 1e6 || std::abs(a.hi) > 1e6 ||
      a.hi - a.lo > 6)
    return periodic(a, is_tan);
  constexpr double kPi = 3.141592653589793;
  const double offset = op == tpg::Opcode::cos ? 0.0 : kPi / 2;
  auto f = [op](double x) {
    return op == tpg::Opcode::cos   ? std::cos(x)
           : op == tpg::Opcode::sin ? std::sin(x)
                                    : std::tan(x);
  };
  double lo = std::min(f(a.lo), f(a.hi)), hi = std::max(f(a.lo), f(a.hi));
  lo = widened_by(lo, 4, -kInf);
  hi = widened_by(hi, 4, kInf);
  const double first = std::floor((a.lo - offset) / kPi) - 1,
               last = std::ceil((a.hi - offset) / kPi) + 1;
  for (double k = first; k <= last; ++k) {
    const double c = offset + k * kPi;
    const double slack = 1e-9 * std::max(1.0, std::abs(c));
    if (c < a.lo - slack || c > a.hi + slack) continue;
    if (is_tan) return whole(a.may_nan);  // a pole inside: any value
    // cos: a maximum at even k, a minimum at odd k; sin (offset pi/2): the same.
    if (std::fmod(std::abs(k), 2.0) == 0)
      hi = 1.0;
    else
      lo = -1.0;
  }
  if (!is_tan) {
    lo = std::max(lo, -1.0);
    hi = std::min(hi, 1.0);
  }
  return {lo, hi, a.may_nan};
}
}  // namespace

double BidInterval::ranked_lo() const { return may_nan || !has_value() ? -kInf : lo; }
double BidInterval::ranked_hi() const { return has_value() ? hi : -kInf; }

BidInterval apply_interval(tpg::Opcode op, const BidInterval& a, const BidInterval& b,
                           PeriodicBounds periodic_bounds) {
  using tpg::Opcode;
  const int arity = tpg::opcode_arity(op);
  // Single values: compute exactly as the engine does.
  if (single(a) && (arity == 1 || single(b))) {
    const double r = tpg::apply_opcode(op, a.lo, b.lo);
    return std::isnan(r) ? nan_only() : BidInterval{r, r, false};
  }
  if (arity == 2 && (!a.has_value() || !b.has_value())) {
    // One side is NaN only.
    // max(a, NaN) = min(a, NaN) = a
    if ((op == Opcode::max || op == Opcode::min) && a.has_value()) return {a.lo, a.hi, a.may_nan};
    return nan_only();
  }
  // One rule per opcode below (no default, so -Wswitch names a missing one); this count makes a
  // new opcode fail to build here until its sound interval rule is written.
  static_assert(tpg::kOpcodeCount == 12, "a new opcode needs its interval rule in this switch");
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
    case Opcode::min: {
      // (b < a) ? b : a. A NaN b returns a, a NaN a returns a (NaN).
      const double hi = b.may_nan ? a.hi : std::min(a.hi, b.hi);
      return {std::min(a.lo, b.lo), hi, a.may_nan};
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
    case Opcode::sin:
    case Opcode::tan:
      if (periodic_bounds == PeriodicBounds::kTight) return tight_periodic(op, a);
      return periodic(a, op == Opcode::tan);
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

ProgramBounds::ProgramBounds(const tpg::Agent& agent, const tpg::Program& program,
                             PeriodicBounds periodic)
    : constants_(program.constants),
      nb_registers_(agent.nb_registers),
      observation_size_(static_cast<std::size_t>(agent.observation_size)),
      periodic_(periodic) {
  const tpg::ProgramAnalysis analysis = tpg::analyse_program(agent, program);
  const std::vector<tpg::Opcode> ops = tpg::instruction_opcodes(agent);
  auto operand = [&](const tpg::Operand& o) -> Operand {
    switch (o.source) {
      case tpg::kRegisters:
        return {tpg::kRegisters, static_cast<std::uint32_t>(o.location % agent.nb_registers)};
      case tpg::kConstants:
        return {tpg::kConstants, static_cast<std::uint32_t>(o.location % agent.nb_constants)};
      default:
        return {tpg::kObservation, static_cast<std::uint32_t>(o.location % agent.observation_size)};
    }
  };
  for (std::size_t l = 0; l < program.lines.size(); ++l) {
    if (!analysis.effective[l]) continue;
    const tpg::Line& line = program.lines[l];
    const tpg::Opcode op = ops[line.instruction];
    const Operand a = operand(line.operands[0]);
    lines_.push_back(
        {op, line.destination, a, tpg::opcode_arity(op) > 1 ? operand(line.operands[1]) : a});
  }
}

BidInterval ProgramBounds::operator()(const double* obs_lo, const double* obs_hi,
                                      std::vector<BidInterval>& reg) const {
  reg.assign(static_cast<std::size_t>(nb_registers_), BidInterval{0, 0, false});
  auto value = [&](const Operand& o) -> BidInterval {
    switch (o.source) {
      case tpg::kRegisters:
        return reg[o.index];
      case tpg::kConstants: {
        const double c = constants_[o.index];
        return std::isnan(c) ? nan_only() : BidInterval{c, c, false};
      }
      default:
        return {obs_lo[o.index], obs_hi[o.index], false};
    }
  };
  for (const Line& line : lines_)
    reg[line.destination] = apply_interval(line.op, value(line.a), value(line.b), periodic_);
  return reg[0];
}

BidInterval ProgramBounds::uniform(double lo, double hi) const {
  const std::vector<double> los(observation_size_, lo), his(observation_size_, hi);
  std::vector<BidInterval> registers;
  return (*this)(los.data(), his.data(), registers);
}

BidInterval program_bid_bounds(const tpg::Agent& agent, const tpg::Program& program, double obs_lo,
                               double obs_hi) {
  return ProgramBounds(agent, program).uniform(obs_lo, obs_hi);
}

}  // namespace tpgx::explain
