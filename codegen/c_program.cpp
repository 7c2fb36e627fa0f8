#include "codegen/c_program.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <sstream>

#include "core/tpg/program_analysis.hpp"

namespace tpgx::codegen {

using tpg::Opcode;

namespace {

// The C form of every instruction, in opcode order: $a and $b are the operands, $f the `f` of
// single-precision libm names, $0 the zero literal. Each is the expression of TPGX_INSTRUCTIONS.
struct CForm {
  Opcode op;
  const char* form;
  bool libm;
};
constexpr CForm kForms[] = {
    {Opcode::minus, "$a - $b", false},
    {Opcode::add, "$a + $b", false},
    {Opcode::mult, "$a * $b", false},
    {Opcode::div, "$a / $b", false},
    {Opcode::max, "$a < $b ? $b : $a", false},
    {Opcode::exp, "exp$f($a)", true},
    {Opcode::ln, "log$f($a)", true},
    {Opcode::cos, "cos$f($a)", true},
    {Opcode::sin, "sin$f($a)", true},
    {Opcode::tan, "tan$f($a)", true},
    {Opcode::relu, "$a > $0 ? $a : $0", false},
    {Opcode::min, "$b < $a ? $b : $a", false},
};
// An instruction added to TPGX_INSTRUCTIONS needs its C form here, in the same place.
static_assert(std::size(kForms) == static_cast<std::size_t>(tpg::kOpcodeCount));
constexpr bool forms_in_opcode_order() {
  for (std::size_t i = 0; i < std::size(kForms); ++i)
    if (static_cast<std::size_t>(kForms[i].op) != i) return false;
  return true;
}
static_assert(forms_in_opcode_order());

template <class T>
T apply_typed(Opcode op, T a, [[maybe_unused]] T b) {
  switch (op) {
#define TPGX_CODEGEN_APPLY(name, arity, expr) \
  case Opcode::name:                          \
    return static_cast<T>(expr);
    TPGX_INSTRUCTIONS(TPGX_CODEGEN_APPLY)
#undef TPGX_CODEGEN_APPLY
    case Opcode::count:
      break;
  }
  return T(0);
}

// A register's content while the program is emitted: a value known now, or a C expression.
struct Value {
  bool known = true;
  double value = 0.0;  // registers start at 0, as the engine zeroes them
  std::string expr;
};

std::string operand_text(const Value& v, Precision precision) {
  return v.known ? c_literal(v.value, precision) : v.expr;
}

std::string fill_form(const CForm& form, const std::string& a, const std::string& b,
                      Precision precision) {
  std::string out;
  for (const char* c = form.form; *c; ++c) {
    if (*c != '$') {
      out += *c;
      continue;
    }
    switch (*++c) {
      case 'a':
        out += a;
        break;
      case 'b':
        out += b;
        break;
      case 'f':
        if (precision == Precision::kFloat) out += 'f';
        break;
      default:  // '0'
        out += c_literal(0.0, precision);
        break;
    }
  }
  return out;
}

// `tag` followed by `n` (appended rather than concatenated: GCC 12's -Wrestrict misfires on
// "literal" + std::string).
std::string tagged(const char* tag, std::size_t n, const char* end = "") {
  std::string s(tag);
  s += std::to_string(n);
  s += end;
  return s;
}

// "r3", "c1" or "in[12]": an operand as the line reads it (locations already reduced).
std::string operand_name(const tpg::Agent& agent, const tpg::Operand& o) {
  switch (o.source) {
    case tpg::kRegisters:
      return tagged("r", o.location % agent.nb_registers);
    case tpg::kConstants:
      return tagged("c", o.location % agent.nb_constants);
    default:
      return tagged("in[", o.location % agent.observation_size, "]");
  }
}

}  // namespace

std::string_view c_type(Precision precision) {
  return precision == Precision::kDouble ? "double" : "float";
}

std::string c_literal(double value, Precision precision) {
  const bool single = precision == Precision::kFloat;
  if (std::isnan(value)) return "NAN";
  if (std::isinf(value)) return value > 0 ? "INFINITY" : "(-INFINITY)";
  const double exact = single ? static_cast<double>(static_cast<float>(value)) : value;
  if (exact == 0.0)
    return std::signbit(exact) ? (single ? "(-0.0f)" : "(-0.0)") : (single ? "0.0f" : "0.0");
  char text[64];
  std::snprintf(text, sizeof text, "%a", std::fabs(exact));
  std::string out = text;
  if (single) out += 'f';
  return std::signbit(exact) ? "(-" + out + ")" : out;
}

bool is_libm_call(Opcode op) { return kForms[static_cast<std::size_t>(op)].libm; }

double apply_in(Opcode op, double a, double b, Precision precision) {
  if (precision == Precision::kDouble) return tpg::apply_opcode(op, a, b);
  return apply_typed<float>(op, static_cast<float>(a), static_cast<float>(b));
}

CProgram emit_program(const tpg::Agent& agent, std::uint32_t index, const std::string& prefix,
                      Precision precision) {
  const tpg::Program& program = agent.programs.at(index);
  const tpg::ProgramAnalysis analysis = tpg::analyse_program(agent, program);
  const std::vector<Opcode> ops = tpg::instruction_opcodes(agent);
  const std::string type(c_type(precision));
  CProgram out;
  out.program = index;
  out.total_lines = static_cast<std::uint32_t>(program.lines.size());
  out.effective_lines = static_cast<std::uint32_t>(analysis.effective_count);

  std::vector<Value> registers(static_cast<std::size_t>(agent.nb_registers));
  std::ostringstream body;
  for (std::size_t l = 0; l < program.lines.size(); ++l) {
    if (!analysis.effective[l]) continue;
    const tpg::Line& line = program.lines[l];
    const Opcode op = ops[line.instruction];
    const int arity = tpg::opcode_arity(op);
    Value operand[2];
    std::string names[2];
    for (int k = 0; k < arity; ++k) {
      const tpg::Operand& o = line.operands[k];
      names[k] = operand_name(agent, o);
      switch (o.source) {
        case tpg::kRegisters:
          operand[k] = registers[o.location % agent.nb_registers];
          break;
        case tpg::kConstants:
          operand[k].value = program.constants[o.location % agent.nb_constants];
          break;
        default:
          operand[k].known = false;
          operand[k].expr = names[k];
          break;
      }
    }
    if (arity < 2) operand[1] = operand[0];  // never read: unary instructions ignore it
    std::string what = "line " + std::to_string(l) + ": r" + std::to_string(line.destination) +
                       " = " + std::string(tpg::opcode_name(op)) + "(" + names[0];
    if (arity > 1) what += ", " + names[1];
    what += ")";
    Value& dest = registers[line.destination];
    if (operand[0].known && operand[1].known) {
      const double v = apply_in(op, operand[0].value, operand[1].value, precision);
      body << "  /* " << what << " = " << c_literal(v, precision) << ", known here */\n";
      dest = Value{true, v, {}};
      continue;
    }
    const std::string a = operand_text(operand[0], precision);
    const std::string b = operand_text(operand[1], precision);
    const std::string var = tagged("v", l);
    body << "  const " << type << " " << var << " = "
         << fill_form(kForms[static_cast<std::size_t>(op)], a, b, precision) << "; /* " << what
         << " */\n";
    dest = Value{false, 0.0, var};
    ++out.operations;
    if (is_libm_call(op)) ++out.libm_calls;
  }
  const Value& result = registers[0];
  if (result.known) {
    out.constant = true;
    out.constant_bid = result.value;
    out.operations = out.libm_calls = 0;
    return out;
  }
  out.function_name = prefix + tagged("_p", index);
  std::ostringstream f;
  f << "/* program " << index << ": " << out.total_lines << " lines, " << out.effective_lines
    << " effective; reads";
  for (std::uint16_t beam : analysis.read_set) f << " in[" << beam << "]";
  f << " */\n";
  std::string upper;
  for (char c : prefix) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  f << "static " << type << " " << out.function_name << "(const " << type << "* in) {\n"
    << body.str() << "  " << upper << "_ON_PROGRAM(" << index << ");\n"
    << "  return " << result.expr << ";\n}\n";
  out.definition = f.str();
  return out;
}

}  // namespace tpgx::codegen
