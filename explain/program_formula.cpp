#include "explain/program_formula.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>

#include "core/tpg/program_analysis.hpp"

namespace tpgx::explain {
namespace {

using tpg::Opcode;

bool is_constant(const FormulaNode& n, double v) {
  return n.kind == FormulaNode::kConstant &&
         std::bit_cast<std::uint64_t>(n.value) == std::bit_cast<std::uint64_t>(v);
}

// Builds the node array with every node interned (the same operation on the same operands is one
// node), so subexpressions computed twice by a program are found as shared.
class FormulaBuilder {
 public:
  std::uint32_t constant(double v) {
    FormulaNode n;
    n.kind = FormulaNode::kConstant;
    n.value = v;
    return intern(n);
  }
  std::uint32_t input(std::uint32_t index) {
    FormulaNode n;
    n.kind = FormulaNode::kInput;
    n.input = index;
    return intern(n);
  }
  std::uint32_t operation(Opcode op, std::uint32_t a, std::uint32_t b) {
    const bool unary = tpg::opcode_arity(op) == 1;
    if (unary) b = a;
    const FormulaNode& x = nodes_[a];
    const FormulaNode& y = nodes_[b];
    // Constant operands: the engine's own instruction on the numbers, so the bits are its.
    if (x.kind == FormulaNode::kConstant && y.kind == FormulaNode::kConstant)
      return constant(tpg::apply_opcode(op, x.value, y.value));
    // Rewrites that give the same bits for every value of the other operand (NaN stays NaN).
    switch (op) {
      case Opcode::mult:
        if (is_constant(y, 1.0)) return a;
        if (is_constant(x, 1.0)) return b;
        break;
      case Opcode::div:
        if (is_constant(y, 1.0)) return a;
        break;
      case Opcode::minus:
        if (is_constant(y, 0.0)) return a;  // x - (+0) is x, -0 included
        break;
      case Opcode::add:
        if (is_constant(y, -0.0)) return a;  // x + (-0) is x; x + (+0) is not (-0 + 0 = +0)
        if (is_constant(x, -0.0)) return b;
        break;
      case Opcode::max:
        if (a == b) return a;
        // (x < -inf) ? -inf : x is x for every x, NaN included.
        if (is_constant(y, -std::numeric_limits<double>::infinity())) return a;
        break;
      case Opcode::min:
        if (a == b) return a;
        // (inf < x) ? inf : x is x for every x, NaN included.
        if (is_constant(y, std::numeric_limits<double>::infinity())) return a;
        break;
      case Opcode::relu:
        if (x.kind == FormulaNode::kOperation && x.op == Opcode::relu) return a;
        break;
      default:
        break;
    }
    FormulaNode n;
    n.kind = FormulaNode::kOperation;
    n.op = op;
    n.a = a;
    n.b = b;
    // a + b and a * b give the same bits either way round: one node for both orders (written
    // in the order first met).
    const bool commutes = op == Opcode::add || op == Opcode::mult;
    return intern(n, commutes && b < a);
  }
  std::vector<FormulaNode>& nodes() { return nodes_; }

 private:
  using Key = std::tuple<int, int, std::uint32_t, std::uint32_t, std::uint64_t, std::uint32_t>;
  std::uint32_t intern(const FormulaNode& n, bool swapped_key = false) {
    const Key key{n.kind,
                  static_cast<int>(n.op),
                  swapped_key ? n.b : n.a,
                  swapped_key ? n.a : n.b,
                  std::bit_cast<std::uint64_t>(n.value),
                  n.input};
    const auto [it, added] = index_.emplace(key, static_cast<std::uint32_t>(nodes_.size()));
    if (added) nodes_.push_back(n);
    return it->second;
  }
  std::vector<FormulaNode> nodes_;
  std::map<Key, std::uint32_t> index_;
};

const char* infix_symbol(Opcode op) {
  switch (op) {
    case Opcode::add:
      return "+";
    case Opcode::minus:
      return "-";
    case Opcode::mult:
      return "*";
    case Opcode::div:
      return "/";
    default:
      return nullptr;
  }
}
// (Appending, not "(" + text: GCC 12 misreports short literals + std::string, -Wrestrict.)
std::string parenthesised(const std::string& text) {
  std::string out(1, '(');
  out += text;
  out += ')';
  return out;
}
std::string shared_name(std::size_t k) {
  std::string out(1, 's');
  out += std::to_string(k + 1);
  return out;
}

int precedence(Opcode op) { return op == Opcode::add || op == Opcode::minus ? 1 : 2; }
constexpr int kAtom = 3;

class FormulaPrinter {
 public:
  FormulaPrinter(const ProgramFormula& f, const InputNames& names, bool exact)
      : f_(f), names_(names), exact_(exact), name_of_(f.nodes.size(), -1) {
    for (std::size_t k = 0; k < f.shared.size(); ++k) name_of_[f.shared[k]] = static_cast<int>(k);
  }

  // The text of node `id`; a shared node is written as its name unless `define` is set.
  std::string text(std::uint32_t id, bool define = false) const {
    int unused = 0;
    return text(id, define, unused);
  }

 private:
  std::string number(double v) const {
    if (exact_) return exact_number_text(v);
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
  }

  // `prec` receives the precedence of what was written (kAtom for names, numbers and calls).
  std::string text(std::uint32_t id, bool define, int& prec) const {
    prec = kAtom;
    if (!define && name_of_[id] >= 0) return shared_name(static_cast<std::size_t>(name_of_[id]));
    const FormulaNode& n = f_.nodes[id];
    if (n.kind == FormulaNode::kConstant) return number(n.value);
    if (n.kind == FormulaNode::kInput) return names_.name(n.input);
    const char* symbol = infix_symbol(n.op);
    if (!symbol) {
      std::string out(tpg::opcode_name(n.op));
      out += '(';
      out += text(n.a, false);
      if (tpg::opcode_arity(n.op) > 1) {
        out += ", ";
        out += text(n.b, false);
      }
      out += ')';
      return out;
    }
    const FormulaNode& right = f_.nodes[n.b];
    // x + (-c) is written x - c, x - (-c) as x + c: IEEE defines x - y as x + (-y).
    Opcode shown = n.op;
    std::string right_text;
    int right_prec = kAtom;
    if ((n.op == Opcode::add || n.op == Opcode::minus) && name_of_[n.b] < 0 &&
        right.kind == FormulaNode::kConstant && std::signbit(right.value) &&
        !std::isnan(right.value)) {
      shown = n.op == Opcode::add ? Opcode::minus : Opcode::add;
      right_text = number(-right.value);
    } else {
      right_text = text(n.b, false, right_prec);
    }
    int left_prec = kAtom;
    std::string left_text = text(n.a, false, left_prec);
    prec = precedence(shown);
    // Left-associative, and floating-point sums are not associative: a right operand of the
    // same precedence keeps its parentheses (a - (b - c), a + (b + c)).
    if (left_prec < prec) left_text = parenthesised(left_text);
    if (right_prec <= prec) right_text = parenthesised(right_text);
    std::string out = std::move(left_text);
    out += ' ';
    out += infix_symbol(shown);
    out += ' ';
    out += right_text;
    return out;
  }

  const ProgramFormula& f_;
  const InputNames& names_;
  bool exact_;
  std::vector<int> name_of_;
};

}  // namespace

std::string exact_number_text(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

ProgramFormula program_formula(const tpg::Agent& agent, const tpg::Program& program) {
  const tpg::ProgramAnalysis analysis = tpg::analyse_program(agent, program);
  const std::vector<Opcode> ops = tpg::instruction_opcodes(agent);
  const auto nreg = static_cast<std::uint32_t>(agent.nb_registers);
  const auto nconst = static_cast<std::uint32_t>(agent.nb_constants);
  const auto nobs = static_cast<std::uint32_t>(agent.observation_size);
  FormulaBuilder b;
  std::vector<std::uint32_t> reg(nreg, b.constant(0.0));  // registers start at 0
  const auto operand = [&](const tpg::Operand& o) -> std::uint32_t {
    switch (o.source) {
      case tpg::kRegisters:
        return reg[o.location % nreg];
      case tpg::kConstants:
        return b.constant(program.constants[o.location % nconst]);
      default:
        return b.input(o.location % nobs);
    }
  };
  for (std::size_t l = 0; l < program.lines.size(); ++l) {
    if (!analysis.effective[l]) continue;  // introns cannot change register 0
    const tpg::Line& line = program.lines[l];
    const Opcode op = ops[line.instruction];
    const std::uint32_t x = operand(line.operands[0]);
    const std::uint32_t y = tpg::opcode_arity(op) > 1 ? operand(line.operands[1]) : x;
    reg[line.destination % nreg] = b.operation(op, x, y);
  }

  // Keep what the result depends on, renumbered in the same (children-first) order.
  const std::vector<FormulaNode>& all = b.nodes();
  std::vector<char> keep(all.size(), 0);
  keep[reg[0]] = 1;
  for (std::size_t i = all.size(); i-- > 0;)
    if (keep[i] && all[i].kind == FormulaNode::kOperation) keep[all[i].a] = keep[all[i].b] = 1;
  std::vector<std::uint32_t> new_id(all.size(), 0);
  ProgramFormula f;
  f.effective_lines = static_cast<std::size_t>(analysis.effective_count);
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!keep[i]) continue;
    FormulaNode n = all[i];
    if (n.kind == FormulaNode::kOperation) {
      n.a = new_id[n.a];
      n.b = new_id[n.b];
    }
    if (n.kind == FormulaNode::kInput) f.inputs.push_back(n.input);
    new_id[i] = static_cast<std::uint32_t>(f.nodes.size());
    f.nodes.push_back(n);
  }
  f.result = new_id[reg[0]];
  std::sort(f.inputs.begin(), f.inputs.end());
  std::vector<int> uses(f.nodes.size(), 0);
  for (const FormulaNode& n : f.nodes)
    if (n.kind == FormulaNode::kOperation) {
      ++uses[n.a];
      if (tpg::opcode_arity(n.op) > 1) ++uses[n.b];
    }
  for (std::uint32_t i = 0; i < f.nodes.size(); ++i)
    if (f.nodes[i].kind == FormulaNode::kOperation && uses[i] > 1) f.shared.push_back(i);
  return f;
}

double evaluate_formula(const ProgramFormula& f, const double* observation) {
  std::vector<double> v(f.nodes.size());
  for (std::size_t i = 0; i < f.nodes.size(); ++i) {
    const FormulaNode& n = f.nodes[i];
    switch (n.kind) {
      case FormulaNode::kConstant:
        v[i] = n.value;
        break;
      case FormulaNode::kInput:
        v[i] = observation[n.input];
        break;
      case FormulaNode::kOperation:
        v[i] = tpg::apply_opcode(n.op, v[n.a], v[n.b]);
        break;
    }
  }
  return v[f.result];
}

std::string FormulaText::one_line() const {
  std::string out;
  for (const Definition& d : definitions) out += d.name + " = " + d.expression + "; ";
  return out + "bid = " + bid;
}

FormulaText formula_text(const ProgramFormula& f, const InputNames& names, bool exact) {
  const FormulaPrinter printer(f, names, exact);
  FormulaText t;
  for (std::size_t k = 0; k < f.shared.size(); ++k)
    t.definitions.push_back({shared_name(k), printer.text(f.shared[k], true)});
  t.bid = printer.text(f.result);
  return t;
}

nlohmann::ordered_json formula_json(const ProgramFormula& f, const InputNames& names,
                                    bool with_rounded) {
  nlohmann::ordered_json j;
  if (with_rounded) j["text"] = formula_text(f, names, false).one_line();
  j["exact"] = formula_text(f, names, true).one_line();
  j["inputs"] = f.inputs;
  return j;
}

}  // namespace tpgx::explain
