#include "core/tpg/instruction_set.hpp"

namespace tpgx::tpg {

namespace {
struct Info {
  std::string_view name;
  int arity;
};
constexpr Info kInfo[] = {
#define TPGX_INFO(name, arity, expr) {#name, arity},
    TPGX_INSTRUCTIONS(TPGX_INFO)
#undef TPGX_INFO
};
}  // namespace

std::string_view opcode_name(Opcode op) { return kInfo[static_cast<int>(op)].name; }
int opcode_arity(Opcode op) { return kInfo[static_cast<int>(op)].arity; }

std::optional<Opcode> opcode_from_name(std::string_view name) {
  for (int i = 0; i < kOpcodeCount; ++i)
    if (kInfo[i].name == name) return static_cast<Opcode>(i);
  return std::nullopt;
}

const std::vector<std::string>& study_instruction_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (Opcode op : kStudyInstructions) v.emplace_back(opcode_name(op));
    return v;
  }();
  return names;
}

double apply_opcode(Opcode op, double a, double b) {
  switch (op) {
#define TPGX_APPLY(name, arity, expr) \
  case Opcode::name:                  \
    return expr;
    TPGX_INSTRUCTIONS(TPGX_APPLY)
#undef TPGX_APPLY
    case Opcode::count:
      break;
  }
  return 0.0;
}

}  // namespace tpgx::tpg
