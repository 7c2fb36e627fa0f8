// Program operators in both rule sets (default: program_mutation.hpp; "gegelati-1.4":
// gegelati_program_mutation.hpp): each distribution against exact probabilities computed here,
// with a tolerance the other rule set's probabilities cannot meet (expect_distinguishable).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/tpg/evolution/gegelati_program_mutation.hpp"
#include "core/tpg/evolution/program_mutation.hpp"
#include "tests/tpg/evolution_testing.hpp"

namespace tpgx::tpg {
namespace {

using testing::expect_distinguishable;
using testing::expect_frequencies;

constexpr int kProgramDraws = 100000;
constexpr std::uint8_t kAdd = 1;  // binary instruction of the study's set
constexpr std::uint8_t kExp = 5;  // unary instruction

const ProgramShape kShape{11, 16, 5, 72};

// Operand sources by slot kind: [registers, constants, observation].
struct SourceCounts {
  std::vector<long> read{0, 0, 0}, unread{0, 0, 0};
};

template <class Draw>
SourceCounts count_sources(const std::vector<int>& arity, Draw draw) {
  SourceCounts c;
  for (int i = 0; i < kProgramDraws; ++i) {
    const Line line = draw();
    for (int k = 0; k < kMaxOperands; ++k)
      (k < arity[line.instruction] ? c.read : c.unread)[line.operands[k].source]++;
  }
  return c;
}

TEST(ProgramOperators, RandomLineSourcesDefault) {
  Rng rng(1);
  const std::vector<int> arity = gegelati_line_space(testing::study_shape()).arity;
  const SourceCounts c = count_sources(arity, [&] { return random_line(kShape, rng); });
  const std::vector<double> mine{1 / 3.0, 1 / 3.0, 1 / 3.0}, gegelati{0.5, 0.0, 0.5};
  expect_frequencies(c.read, mine, "read slots");
  expect_frequencies(c.unread, mine, "unread slots");
  expect_distinguishable(mine, gegelati, kProgramDraws, "read slots");
}

// GEGELATI draws a read operand's source among those that can feed a double (registers, the
// observation), never the constants; an unread slot among all three.
TEST(ProgramOperators, RandomLineSourcesGegelati) {
  Rng rng(2);
  const GegelatiLineSpace space = gegelati_line_space(testing::study_shape());
  const SourceCounts c =
      count_sources(space.arity, [&] { return gegelati_random_line(space, rng); });
  const std::vector<double> mine{0.5, 0.0, 0.5}, fallback{1 / 3.0, 1 / 3.0, 1 / 3.0};
  expect_frequencies(c.read, mine, "read slots");
  expect_frequencies(c.unread, fallback, "unread slots");
  expect_distinguishable(mine, fallback, kProgramDraws, "read slots");
}

// Default: a register operand's location is uniform over the 16 registers. GEGELATI: uniform
// over the largest address space (72), taken modulo 16: registers 0..7 get 5/72, 8..15 4/72.
TEST(ProgramOperators, RegisterLocationsInBothRuleSets) {
  const int lines = 3 * kProgramDraws;
  const GegelatiLineSpace space = gegelati_line_space(testing::study_shape());
  std::vector<double> uniform(16, 1 / 16.0), biased(16);
  for (int r = 0; r < 16; ++r) biased[static_cast<std::size_t>(r)] = (r < 8 ? 5 : 4) / 72.0;
  for (const EvolutionMode mode : {EvolutionMode::kTpgExplain, EvolutionMode::kGegelati14}) {
    const bool gegelati = mode == EvolutionMode::kGegelati14;
    Rng rng(3);
    std::vector<long> registers(16, 0);
    long samples = 0;
    int largest = 0;
    for (int i = 0; i < lines; ++i) {
      const Line line = gegelati ? gegelati_random_line(space, rng) : random_line(kShape, rng);
      for (const Operand& o : line.operands) {
        largest = std::max<int>(largest, o.location);
        if (o.source != kRegisters) continue;
        ++registers[o.location % 16];
        ++samples;
      }
    }
    expect_frequencies(registers, gegelati ? biased : uniform, testing::mode_name(mode));
    expect_distinguishable(gegelati ? biased : uniform, gegelati ? uniform : biased,
                           static_cast<double>(samples), testing::mode_name(mode));
    EXPECT_EQ(largest, 71) << "locations of every source reach the observation's last index";
  }
}

// Which part of a line one alteration changed.
enum Change { kInstruction, kDestination, kSource0, kLocation0, kSource1, kLocation1, kNothing };
Change classify(const Line& before, const Line& after) {
  if (after.instruction != before.instruction) return kInstruction;
  if (after.destination != before.destination) return kDestination;
  for (int k = 0; k < 2; ++k) {
    if (after.operands[k].source != before.operands[k].source) return k ? kSource1 : kSource0;
    if (after.operands[k].location != before.operands[k].location)
      return k ? kLocation1 : kLocation0;
  }
  return kNothing;
}

Line sample_line() {
  Line line;
  line.instruction = kAdd;
  line.destination = 3;
  line.operands[0] = {kRegisters, 5};
  line.operands[1] = {kObservation, 40};
  return line;
}

// The default alteration: one of 6 fields uniformly, re-drawn (an operand's source re-draws the
// whole operand, location within the new source), possibly to the same value.
std::vector<double> default_alteration() {
  const double f = 1 / 6.0;
  std::vector<double> p(7, 0.0);
  p[kInstruction] = f * 10 / 11;
  p[kDestination] = f * 15 / 16;
  p[kSource0] = f * 2 / 3;
  p[kLocation0] = f * (1 / 3.0) * 15 / 16 + f * 15 / 16;
  p[kSource1] = f * 2 / 3;
  p[kLocation1] = f * (1 / 3.0) * 71 / 72 + f * 71 / 72;
  p[kNothing] = 1 - p[0] - p[1] - p[2] - p[3] - p[4] - p[5];
  return p;
}

// GEGELATI's alteration: a bit of the 26-bit line (4 instruction, 4 destination, per operand 2
// source and 7 location bits), always to a new value.
std::vector<double> gegelati_alteration() {
  return {4 / 26.0, 4 / 26.0, 2 / 26.0, 7 / 26.0, 2 / 26.0, 7 / 26.0, 0.0};
}

TEST(ProgramOperators, AlterLineDefault) {
  Rng rng(4);
  ProgramMutationParams only_alter;
  only_alter.pDelete = only_alter.pAdd = only_alter.pSwap = only_alter.pConstantMutation = 0;
  only_alter.pMutate = 1;
  std::vector<long> counts(7, 0);
  for (int i = 0; i < kProgramDraws; ++i) {
    Program prog{{sample_line()}, {1, 2, 3, 4, 5}};
    mutate_program(prog, kShape, only_alter, rng);
    ++counts[classify(sample_line(), prog.lines[0])];
  }
  expect_frequencies(counts, default_alteration(), "default");
  expect_distinguishable(default_alteration(), gegelati_alteration(), kProgramDraws, "default");
}

TEST(ProgramOperators, AlterLineGegelati) {
  Rng rng(5);
  const GegelatiLineSpace space = gegelati_line_space(testing::study_shape());
  ASSERT_EQ(space.total_bits(), 26);
  std::vector<long> counts(7, 0), new_instruction(11, 0);
  for (int i = 0; i < kProgramDraws; ++i) {
    Line line = sample_line();
    gegelati_alter_line(line, space, rng);
    const Change change = classify(sample_line(), line);
    ++counts[change];
    if (change == kInstruction) ++new_instruction[line.instruction];
    // A source change swaps registers and observation and keeps the location.
    if (change == kSource0) {
      EXPECT_EQ(line.operands[0].source, kObservation);
    }
    if (change == kSource1) {
      EXPECT_EQ(line.operands[1].source, kRegisters);
    }
  }
  expect_frequencies(counts, gegelati_alteration(), "gegelati");
  expect_distinguishable(gegelati_alteration(), default_alteration(), kProgramDraws, "gegelati");
  std::vector<double> others(11, 0.1);
  others[kAdd] = 0;  // never the current instruction
  expect_frequencies(new_instruction, others, "new instruction");
}

// A new instruction reading an operand whose source cannot feed it (a constant, allowed in the
// unread slot of a unary instruction) re-draws that source only.
TEST(ProgramOperators, GegelatiNewInstructionRedrawsUnreadableSources) {
  Rng rng(6);
  const GegelatiLineSpace space = gegelati_line_space(testing::study_shape());
  std::vector<long> sources(3, 0);
  int binary = 0;
  for (int i = 0; i < kProgramDraws && binary < 20000; ++i) {
    Line line;
    line.instruction = kExp;
    line.operands[0] = {kRegisters, 1};
    line.operands[1] = {kConstants, 2};
    gegelati_alter_line(line, space, rng);
    if (line.instruction == kExp || space.arity[line.instruction] != 2) continue;
    ++binary;
    ++sources[line.operands[1].source];
    EXPECT_EQ(line.operands[1].location, 2);
    EXPECT_EQ(line.operands[0].source, kRegisters);
  }
  expect_frequencies(sources, {0.5, 0.0, 0.5}, "re-drawn source");
}

// No read operand of a GEGELATI-mutated program ever reads a constant (GEGELATI 1.4.0's
// constants are dead with the study's instructions); the default operators let them.
TEST(ProgramOperators, ReadOperandsNeverReadConstantsInGegelatiMode) {
  const GegelatiLineSpace space = gegelati_line_space(testing::study_shape());
  const TrainParams params = testing::params_in(EvolutionMode::kGegelati14);
  auto reads_constant = [&](const Program& prog) {
    for (const Line& line : prog.lines)
      for (int k = 0; k < space.arity[line.instruction]; ++k)
        if (line.operands[k].source == kConstants) return true;
    return false;
  };
  Rng rng(7);
  Program prog = gegelati_random_program(space, params.prog, rng);
  for (int i = 0; i < 20000; ++i) {
    gegelati_mutate_program_once(prog, space, params.prog, rng);
    ASSERT_FALSE(reads_constant(prog)) << "after mutation " << i;
  }
  int defaults_reading = 0;
  for (int i = 0; i < 100; ++i)
    defaults_reading += reads_constant(random_program(kShape, params.prog, rng));
  EXPECT_GT(defaults_reading, 50) << "the default operators do read constants";
}

// GEGELATI's constants: integers uniform in [minConstValue, maxConstValue] (71 values for the
// study's -20..50); ours: doubles uniform in [min, max).
TEST(ProgramOperators, ConstantsInBothRuleSets) {
  const ProgramMutationParams p = testing::params_in(EvolutionMode::kGegelati14).prog;
  Rng rng(8);
  std::vector<long> counts(71, 0);
  for (int i = 0; i < kProgramDraws; ++i) {
    const double c = gegelati_random_constant(p, rng);
    ASSERT_EQ(c, std::trunc(c));
    ASSERT_GE(c, -20);
    ASSERT_LE(c, 50);
    ++counts[static_cast<std::size_t>(c + 20)];
  }
  expect_frequencies(counts, std::vector<double>(71, 1 / 71.0), "gegelati constants");
  int integral = 0;
  for (int i = 0; i < 1000; ++i) {
    const Program prog = random_program(kShape, p, rng);
    for (double c : prog.constants) {
      integral += c == std::trunc(c);
      EXPECT_GE(c, -20);
      EXPECT_LT(c, 50);
    }
  }
  EXPECT_LT(integral, 5) << "default constants are doubles";
}

// A swap in GEGELATI exchanges two distinct lines; ours may draw the same line twice, which
// changes nothing (with an alteration fired too, the loop then stops unswapped half the time).
TEST(ProgramOperators, SwapInBothRuleSets) {
  Line a = sample_line(), b;
  b.instruction = 2;
  b.destination = 7;
  b.operands[0] = {kObservation, 10};
  b.operands[1] = {kRegisters, 9};
  auto matches = [](const Line& x, const Line& y) {
    return (x.instruction == y.instruction) + (x.destination == y.destination) +
           (x.operands[0].source == y.operands[0].source) +
           (x.operands[0].location == y.operands[0].location) +
           (x.operands[1].source == y.operands[1].source) +
           (x.operands[1].location == y.operands[1].location);
  };
  ProgramMutationParams p = testing::params_in(EvolutionMode::kGegelati14).prog;
  p.pDelete = p.pAdd = p.pConstantMutation = 0;
  p.pMutate = p.pSwap = 1;
  const GegelatiLineSpace space = gegelati_line_space(testing::study_shape());
  for (const bool gegelati : {false, true}) {
    Rng rng(9);
    std::vector<long> swapped(2, 0);
    for (int i = 0; i < kProgramDraws; ++i) {
      Program prog{{a, b}, {1, 2, 3, 4, 5}};
      if (gegelati)
        EXPECT_TRUE(gegelati_mutate_program_once(prog, space, p, rng));
      else
        mutate_program(prog, kShape, p, rng);
      ASSERT_TRUE(matches(prog.lines[0], a) >= 4 || matches(prog.lines[0], b) >= 4);
      ++swapped[matches(prog.lines[0], b) >= 4];
    }
    const std::vector<double> mine =
        gegelati ? std::vector<double>{0, 1} : std::vector<double>{0.5, 0.5};
    const std::vector<double> other =
        gegelati ? std::vector<double>{0.5, 0.5} : std::vector<double>{0, 1};
    expect_frequencies(swapped, mine, gegelati ? "gegelati" : "default");
    expect_distinguishable(mine, other, kProgramDraws, gegelati ? "gegelati" : "default");
  }
  // A fired swap of a one-line program changes nothing but counts as a mutation in GEGELATI.
  ProgramMutationParams only_swap = p;
  only_swap.pMutate = 0;
  Rng rng(10);
  Program one{{a}, {1, 2, 3, 4, 5}};
  EXPECT_TRUE(gegelati_mutate_program_once(one, space, only_swap, rng));
  EXPECT_EQ(one.lines[0], a);
}

// Both rule sets: a random program has 1..maxProgramSize lines uniformly, and mutation keeps
// 1..maxProgramSize lines; one trial of delete and add each gives -1 / 0 / +1 lines with 1/3
// each once the loop has made something happen.
TEST(ProgramOperators, ProgramSizesInBothRuleSets) {
  const GegelatiLineSpace space = gegelati_line_space(testing::study_shape());
  for (const EvolutionMode mode : {EvolutionMode::kTpgExplain, EvolutionMode::kGegelati14}) {
    const bool gegelati = mode == EvolutionMode::kGegelati14;
    ProgramMutationParams p = testing::params_in(mode).prog;
    p.maxProgramSize = 8;
    Rng rng(11);
    std::vector<long> sizes(8, 0);
    for (int i = 0; i < kProgramDraws; ++i) {
      const Program prog =
          gegelati ? gegelati_random_program(space, p, rng) : random_program(kShape, p, rng);
      ASSERT_GE(prog.lines.size(), 1u);
      ASSERT_LE(prog.lines.size(), 8u);
      ++sizes[prog.lines.size() - 1];
    }
    expect_frequencies(sizes, std::vector<double>(8, 1 / 8.0), testing::mode_name(mode));

    ProgramMutationParams resize = p;
    resize.pMutate = resize.pSwap = resize.pConstantMutation = 0;
    resize.pDelete = resize.pAdd = 0.5;
    std::vector<long> change(3, 0);
    Program base{std::vector<Line>(4, sample_line()), {1, 2, 3, 4, 5}};
    for (int i = 0; i < kProgramDraws; ++i) {
      Program prog = base;
      if (gegelati)
        while (!gegelati_mutate_program_once(prog, space, resize, rng)) {}
      else
        mutate_program(prog, kShape, resize, rng);
      ++change[prog.lines.size() - 3];
    }
    expect_frequencies(change, {1 / 3.0, 1 / 3.0, 1 / 3.0}, testing::mode_name(mode));
    Program tiny{{sample_line()}, {1, 2, 3, 4, 5}};
    for (int i = 0; i < 2000; ++i) {
      if (gegelati)
        gegelati_mutate_program_once(tiny, space, p, rng);
      else
        mutate_program(tiny, kShape, p, rng);
      ASSERT_GE(tiny.lines.size(), 1u);
      ASSERT_LE(tiny.lines.size(), 8u);
    }
  }
}

// hasIdenticalBehavior compares effective lines only.
TEST(ProgramOperators, GegelatiIdenticalBehaviourIgnoresIntrons) {
  const Agent shape = testing::study_shape();
  Line effective = sample_line();
  effective.destination = 0;
  Line intron = sample_line();
  intron.destination = 9;  // never read afterwards
  const Program a{{intron, effective}, {1, 2, 3, 4, 5}};
  const Program b{{effective}, {7, 7, 7, 7, 7}};
  EXPECT_TRUE(gegelati_identical_behaviour(shape, a, b));
  Program c = b;
  c.lines[0].operands[1].location = 41;
  EXPECT_FALSE(gegelati_identical_behaviour(shape, a, c));
  Program d{{effective, effective}, {1, 2, 3, 4, 5}};  // the first line dies: r0 is rewritten
  EXPECT_TRUE(gegelati_identical_behaviour(shape, d, b));
}

}  // namespace
}  // namespace tpgx::tpg
