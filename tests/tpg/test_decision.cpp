// Decision rules on hand-built graphs: NaN ranks as -inf, ties go to the last edge, a shared
// program runs once per decision, introns are skipped, read sets are the effective reads.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/program_analysis.hpp"
#include "core/util/rng.hpp"

namespace tpgx::tpg {
namespace {

// A program whose bid is observation[beam] (one line: r0 = obs[beam] + r1, r1 = 0).
Program reads(int beam) {
  Program p;
  p.constants.assign(5, 0.0);
  p.lines.push_back({1, 0, {{kObservation, static_cast<std::uint16_t>(beam)}, {kRegisters, 1}}});
  return p;
}
// r0 = ln(r5) = -inf, or r0 = r1 / r2 = 0/0 = NaN.
Program minus_inf() {
  Program p = reads(0);
  p.lines = {{6, 0, {{kRegisters, 5}, {kRegisters, 0}}}};
  return p;
}
Program nan_bid() {
  Program p = reads(0);
  p.lines = {{3, 0, {{kRegisters, 1}, {kRegisters, 2}}}};
  return p;
}

Agent two_level_agent() {
  Agent a;
  a.observation_size = 4;
  for (int i = 0; i < 4; ++i) a.actions.push_back({i, std::to_string(i)});
  a.programs = {reads(0), reads(1), reads(2), nan_bid(), minus_inf()};
  // team 0 (root): edges to team 1 (program 0) and action 0 (program 1)
  // team 1: program 2 -> action 2, program 3 (NaN) -> action 3, program 0 (shared) -> action 1
  a.teams.resize(2);
  a.teams[0].edges = {{0, {VertexRef::kTeam, 1}}, {1, {VertexRef::kAction, 0}}};
  a.teams[1].edges = {
      {2, {VertexRef::kAction, 2}}, {3, {VertexRef::kAction, 3}}, {0, {VertexRef::kAction, 1}}};
  a.roots = compute_roots(a);
  validate_agent(a);
  return a;
}

struct CountingObserver {
  int programs_run = 0, teams = 0;
  void on_team(std::uint32_t) { ++teams; }
  void on_program(std::uint32_t, double) { ++programs_run; }
  void on_edge(std::uint32_t, std::uint32_t, double) {}
  void on_winner(std::uint32_t, std::uint32_t) {}
};

TEST(Decision, FollowsHighestBidAndCountsPath) {
  const Agent a = two_level_agent();
  ASSERT_EQ(a.roots.size(), 1u);
  const CompiledAgent c = compile_agent(a);
  DecisionState s(c);
  const double obs1[4] = {0.9, 0.1, 0.5, 0.0};  // root -> team 1; there obs0=0.9 wins (last edge)
  Decision d = decide(c, s, a.roots[0], obs1);
  EXPECT_EQ(d.action_id, 1);
  EXPECT_EQ(d.path_length, 3u);
  const double obs2[4] = {0.1, 0.9, 0.5, 0.0};  // root -> action 0
  d = decide(c, s, a.roots[0], obs2);
  EXPECT_EQ(d.action_id, 0);
  EXPECT_EQ(d.path_length, 2u);
}

TEST(Decision, TiesGoToTheLastEdge) {
  const Agent a = two_level_agent();
  const CompiledAgent c = compile_agent(a);
  DecisionState s(c);
  const double tie[4] = {0.5, 0.5, 0.5, 0.0};  // root tie -> action 0 (last);
  EXPECT_EQ(decide(c, s, a.roots[0], tie).action_id, 0);
  const double inner_tie[4] = {0.7, 0.2, 0.7, 0.0};  // team 1: program 2 and 0 tie at 0.7 -> last
  EXPECT_EQ(decide(c, s, a.roots[0], inner_tie).action_id, 1);
}

TEST(Decision, NaNRanksAsMinusInfinityAndAllMinusInfPicksLast) {
  Agent a = two_level_agent();
  a.teams[1].edges = {{4, {VertexRef::kAction, 2}}, {3, {VertexRef::kAction, 3}}};
  const CompiledAgent c = compile_agent(a);
  DecisionState s(c);
  const double obs[4] = {0.9, 0.1, 0.5, 0.0};
  // -inf vs NaN(-> -inf): tie at -inf, the last edge wins.
  EXPECT_EQ(decide(c, s, a.roots[0], obs).action_id, 3);
  EXPECT_EQ(ranked_bid(std::nan("")), -INFINITY);
}

TEST(Decision, SharedProgramRunsOncePerDecision) {
  const Agent a = two_level_agent();
  const CompiledAgent c = compile_agent(a);
  DecisionState s(c);
  CountingObserver counter;
  const double obs[4] = {0.9, 0.1, 0.5, 0.0};
  decide(c, s, a.roots[0], obs, counter);
  EXPECT_EQ(counter.teams, 2);
  EXPECT_EQ(counter.programs_run, 4);  // programs 0, 1, 2, 3: program 0 shared, run once
  CountingObserver again;
  decide(c, s, a.roots[0], obs, again);  // a new decision runs them again
  EXPECT_EQ(again.programs_run, 4);
}

TEST(ProgramAnalysis, IntronsAndReadSets) {
  Agent a;
  a.observation_size = 72;
  Program p;
  p.constants.assign(5, 0.0);
  p.lines = {
      {1, 3, {{kObservation, 10}, {kObservation, 11}}},   // r3 = o10 + o11   (effective)
      {1, 4, {{kObservation, 20}, {kObservation, 21}}},   // r4 = ...          (intron: r4 unused)
      {5, 1, {{kRegisters, 3}, {kObservation, 30}}},      // r1 = exp(r3), o30 unread (unary)
      {2, 0, {{kRegisters, 1}, {kObservation, 72 + 5}}},  // r0 = r1 * o5 (location mod 72)
  };
  const ProgramAnalysis an = analyse_program(a, p);
  EXPECT_EQ(an.effective_count, 3);
  EXPECT_EQ(an.effective, (std::vector<char>{1, 0, 1, 1}));
  EXPECT_EQ(an.read_set, (std::vector<std::uint16_t>{5, 10, 11}));
}

TEST(Interpreter, InstructionSemantics) {
  EXPECT_TRUE(std::isnan(apply_opcode(Opcode::max, std::nan(""), 1.0)));
  EXPECT_EQ(apply_opcode(Opcode::max, 1.0, std::nan("")), 1.0);
  EXPECT_TRUE(std::isnan(apply_opcode(Opcode::min, std::nan(""), 1.0)));
  EXPECT_EQ(apply_opcode(Opcode::min, 1.0, std::nan("")), 1.0);
  EXPECT_EQ(apply_opcode(Opcode::min, 2.0, -3.0), -3.0);
  EXPECT_EQ(apply_opcode(Opcode::min, -3.0, 2.0), -3.0);
  EXPECT_EQ(apply_opcode(Opcode::relu, std::nan(""), 0), 0.0);
  EXPECT_EQ(apply_opcode(Opcode::div, 1.0, 0.0), INFINITY);
  EXPECT_EQ(apply_opcode(Opcode::ln, 0.0, 0), -INFINITY);
  EXPECT_EQ(study_instruction_names().size(), 11u);
  EXPECT_EQ(study_instruction_names()[6], "ln");
}

// The reference: every line, introns included, in order, on zeroed registers, with the
// instruction values of apply_opcode and operands resolved as documented (location modulo the
// source's size).
double reference_result(const Agent& a, const Program& p, const std::vector<double>& obs) {
  std::vector<double> reg(static_cast<std::size_t>(a.nb_registers), 0.0);
  const std::vector<Opcode> ops = instruction_opcodes(a);
  auto value = [&](const Operand& o) {
    switch (o.source) {
      case kRegisters:
        return reg[o.location % reg.size()];
      case kConstants:
        return p.constants[o.location % p.constants.size()];
      default:
        return obs[o.location % obs.size()];
    }
  };
  for (const Line& l : p.lines) {
    const Opcode op = ops[l.instruction];
    const double x = value(l.operands[0]);
    reg[l.destination] = apply_opcode(op, x, opcode_arity(op) > 1 ? value(l.operands[1]) : x);
  }
  return reg[0];
}

bool same_value(double x, double y) {
  return (std::isnan(x) && std::isnan(y)) ||
         std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}

// Random programs rich in chains (the shapes that forwarding and fused pairs handle) give the
// reference's result bit for bit; the test also checks that every handler kind was exercised.
// The study's instruction set, or every instruction the engine knows (min too).
void expect_interpreter_matches_reference(bool every_instruction) {
  Agent a;
  a.observation_size = 72;
  a.actions = {{0, "a"}};
  if (every_instruction) {
    a.instruction_names.clear();
    for (int op = 0; op < kOpcodeCount; ++op)
      a.instruction_names.emplace_back(opcode_name(static_cast<Opcode>(op)));
  }
  Rng rng(11);
  for (int p = 0; p < 400; ++p) {
    Program prog;
    for (int k = 0; k < a.nb_constants; ++k) prog.constants.push_back(rng.uniform01() * 4.0 - 2.0);
    const int length = 1 + static_cast<int>(rng.below(40));
    for (int l = 0; l < length; ++l) {
      Line line;
      line.instruction = static_cast<std::uint8_t>(rng.below(a.instruction_names.size()));
      // Few registers, so that lines read what the previous one wrote.
      line.destination = static_cast<std::uint8_t>(rng.below(3));
      for (Operand& o : line.operands) {
        const auto source = static_cast<std::uint8_t>(rng.below(4) == 0   ? kObservation
                                                      : rng.below(4) == 0 ? kConstants
                                                                          : kRegisters);
        o = {source,
             static_cast<std::uint16_t>(source == kRegisters ? rng.below(3) : rng.below(100))};
      }
      prog.lines.push_back(line);
    }
    a.programs.push_back(prog);
  }
  const CompiledAgent c = compile_agent(a);
  int pairs = 0, forwarded_a = 0, forwarded_b = 0;
  for (const ExecLine& l : c.lines) {
    pairs += l.dispatch >= kPairDispatchBase;
    forwarded_a += (l.forward & kForwardA) != 0;
    forwarded_b += (l.forward & kForwardB) != 0;
  }
  EXPECT_GT(pairs, 30);
  EXPECT_GT(forwarded_a, 100);
  EXPECT_GT(forwarded_b, 100);
  std::vector<double> memory = make_memory(c);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> obs(72);
    for (double& v : obs) v = trial == 0 ? 0.0 : rng.uniform01() * 6.0 - 1.0;
    for (std::size_t p = 0; p < a.programs.size(); ++p) {
      // Garbage in the registers: the interpreter must not depend on what a previous run left.
      for (std::uint32_t r = 0; r < c.nb_registers; ++r) memory[r] = 1e9 + r;
      const double got = run_program(c, c.programs[p], memory.data(), obs.data());
      const double want = reference_result(a, a.programs[p], obs);
      ASSERT_TRUE(same_value(got, want))
          << "program " << p << " trial " << trial << ": " << got << " vs " << want;
    }
  }
}

TEST(Interpreter, ForwardingAndFusedPairsMatchTheLineByLineReference) {
  expect_interpreter_matches_reference(false);
}

TEST(Interpreter, EveryInstructionMatchesTheLineByLineReference) {
  expect_interpreter_matches_reference(true);
}

}  // namespace
}  // namespace tpgx::tpg
