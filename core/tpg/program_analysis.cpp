#include "core/tpg/program_analysis.hpp"

#include <algorithm>
#include <stdexcept>

namespace tpgx::tpg {

std::vector<Opcode> instruction_opcodes(const Agent& agent) {
  std::vector<Opcode> ops;
  for (const auto& name : agent.instruction_names) {
    auto op = opcode_from_name(name);
    if (!op) throw std::invalid_argument("unknown instruction '" + name + "'");
    ops.push_back(*op);
  }
  return ops;
}

std::vector<int> instruction_arities(const Agent& agent) {
  std::vector<int> arity;
  for (Opcode op : instruction_opcodes(agent)) arity.push_back(opcode_arity(op));
  return arity;
}

ProgramAnalysis analyse_program(const Agent& agent, const Program& program) {
  const std::vector<int> arity = instruction_arities(agent);
  const int nreg = agent.nb_registers;
  ProgramAnalysis out;
  out.effective.assign(program.lines.size(), 0);
  std::vector<char> live(static_cast<std::size_t>(nreg), 0);
  live[0] = 1;
  std::vector<std::uint16_t> reads;
  for (std::size_t i = program.lines.size(); i-- > 0;) {
    const Line& line = program.lines[i];
    if (!live[line.destination]) continue;
    out.effective[i] = 1;
    ++out.effective_count;
    live[line.destination] = 0;
    for (int k = 0; k < arity[line.instruction]; ++k) {
      const Operand& op = line.operands[k];
      if (op.source == kRegisters) live[op.location % nreg] = 1;
      if (op.source == kObservation)
        reads.push_back(static_cast<std::uint16_t>(op.location % agent.observation_size));
    }
  }
  std::sort(reads.begin(), reads.end());
  reads.erase(std::unique(reads.begin(), reads.end()), reads.end());
  out.read_set = std::move(reads);
  return out;
}

}  // namespace tpgx::tpg
