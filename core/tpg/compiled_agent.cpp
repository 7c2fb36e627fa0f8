#include "core/tpg/compiled_agent.hpp"

#include "core/tpg/program_analysis.hpp"

namespace tpgx::tpg {

namespace {
// Marks fusable pairs greedily from the first line: the first line of a pair gets the pair's
// handler, which also runs the second and skips it.
void fuse_pairs(ExecLine* lines, std::uint32_t count) {
  for (std::uint32_t l = 0; l + 1 < count; ++l) {
    const ExecLine& first = lines[l];
    const ExecLine& second = lines[l + 1];
    if (fusable_index(first.op) < 0 || fusable_index(second.op) < 0) continue;
    if (first.forward > kForwardA || second.forward != kForwardA) continue;
    lines[l].dispatch =
        static_cast<std::uint8_t>(pair_dispatch(first.op, first.forward, second.op));
    ++l;
  }
}
}  // namespace

CompiledAgent compile_agent(const Agent& agent) {
  CompiledAgent c;
  const std::vector<Opcode> ops = instruction_opcodes(agent);
  c.nb_registers = static_cast<std::uint32_t>(agent.nb_registers);
  c.observation_size = static_cast<std::uint32_t>(agent.observation_size);
  const std::uint32_t const_base = c.nb_registers;
  const std::uint32_t nconst = static_cast<std::uint32_t>(agent.nb_constants);

  for (std::size_t p = 0; p < agent.programs.size(); ++p) {
    const Program& prog = agent.programs[p];
    const ProgramAnalysis analysis = analyse_program(agent, prog);
    const std::uint32_t pool_offset =
        const_base + static_cast<std::uint32_t>(c.constant_pool.size());
    c.constant_pool.insert(c.constant_pool.end(), prog.constants.begin(), prog.constants.end());
    ExecProgram ep{static_cast<std::uint32_t>(c.lines.size()),
                   0,
                   static_cast<std::uint32_t>(c.read_pool.size()),
                   static_cast<std::uint32_t>(analysis.read_set.size()),
                   static_cast<std::uint32_t>(prog.lines.size()),
                   static_cast<std::uint32_t>(c.zero_pool.size()),
                   0};
    auto resolve = [&](const Operand& o) -> std::uint32_t {
      switch (o.source) {
        case kRegisters:
          return o.location % c.nb_registers;
        case kConstants:
          return pool_offset + o.location % nconst;
        default:
          return kObservationOperand | (o.location % c.observation_size);
      }
    };
    for (std::size_t l = 0; l < prog.lines.size(); ++l) {
      if (!analysis.effective[l]) continue;
      const Line& line = prog.lines[l];
      const Opcode op = ops[line.instruction];
      const std::uint32_t a = resolve(line.operands[0]);
      const std::uint32_t b = opcode_arity(op) > 1 ? resolve(line.operands[1]) : a;
      std::uint8_t forward = 0;
      if (c.lines.size() > ep.first_line) {
        const std::uint32_t previous = c.lines.back().destination;
        if (a == previous) forward |= kForwardA;
        if (opcode_arity(op) > 1 && b == previous) forward |= kForwardB;
      }
      c.lines.push_back({op, line.destination, forward,
                         static_cast<std::uint8_t>(single_dispatch(op, forward)), a, b});
    }
    ep.line_count = static_cast<std::uint32_t>(c.lines.size()) - ep.first_line;
    fuse_pairs(c.lines.data() + ep.first_line, ep.line_count);
    // Registers read before being written need their reset; r0 too when nothing writes it.
    std::vector<char> written(c.nb_registers, 0), needs_zero(c.nb_registers, 0);
    for (std::uint32_t l = ep.first_line; l < ep.first_line + ep.line_count; ++l) {
      const ExecLine& line = c.lines[l];
      for (std::uint32_t operand : {line.a, line.b})
        if (operand < c.nb_registers && !written[operand]) needs_zero[operand] = 1;
      written[line.destination] = 1;
    }
    if (!written[0]) needs_zero[0] = 1;
    for (std::uint32_t r = 0; r < c.nb_registers; ++r)
      if (needs_zero[r]) c.zero_pool.push_back(static_cast<std::uint8_t>(r));
    ep.zero_count = static_cast<std::uint32_t>(c.zero_pool.size()) - ep.first_zero;
    c.read_pool.insert(c.read_pool.end(), analysis.read_set.begin(), analysis.read_set.end());
    c.programs.push_back(ep);
  }
  for (const Team& team : agent.teams) {
    c.teams.push_back({static_cast<std::uint32_t>(c.edges.size()),
                       static_cast<std::uint32_t>(team.edges.size())});
    for (const Edge& e : team.edges) {
      const std::uint32_t dest =
          e.destination.is_team() ? e.destination.index : (kActionBit | e.destination.index);
      c.edges.push_back({e.program, dest});
    }
  }
  for (const ActionVertex& a : agent.actions) c.action_ids.push_back(a.id);
  c.roots = agent.roots;
  c.memory_size = const_base + static_cast<std::uint32_t>(c.constant_pool.size());
  return c;
}

std::vector<double> make_memory(const CompiledAgent& agent) {
  std::vector<double> memory(agent.memory_size, 0.0);
  std::copy(agent.constant_pool.begin(), agent.constant_pool.end(),
            memory.begin() + agent.nb_registers);
  return memory;
}

}  // namespace tpgx::tpg
