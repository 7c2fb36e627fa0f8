// Programs as formulas: every folded formula, evaluated on numbers and parsed back from its exact
// text, gives the engine's bid bit for bit (NaN equal to NaN) on the GEGELATI fixture agents and
// observations and on random agents with constants; the text reads as intended.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <map>
#include <string>

#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/interpreter.hpp"
#include "core/util/csv.hpp"
#include "core/util/rng.hpp"
#include "explain/program_formula.hpp"
#include "tests/explain/explain_testing.hpp"

namespace tpgx::explain {
namespace {

using explain_test::same_bits;

// Reads "s1 = E; ...; bid = E" and evaluates it on an observation, left to right with the
// engine's instructions: an independent reading of the printed text.
class FormulaReader {
 public:
  FormulaReader(const std::string& text, const double* observation) : s_(text), obs_(observation) {}

  double bid() {
    while (true) {
      const std::string name = identifier();
      expect('=');
      const double v = expr();
      if (name == "bid") {
        skip();
        if (pos_ != s_.size()) fail("text after the bid");
        return v;
      }
      defs_[name] = v;
      expect(';');
    }
  }

 private:
  [[noreturn]] void fail(const std::string& why) {
    throw std::runtime_error(why + " at " + std::to_string(pos_) + " in: " + s_);
  }
  void skip() {
    while (pos_ < s_.size() && s_[pos_] == ' ') ++pos_;
  }
  void expect(char c) {
    skip();
    if (pos_ >= s_.size() || s_[pos_] != c) fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  bool peek(char c) {
    skip();
    return pos_ < s_.size() && s_[pos_] == c;
  }
  std::string identifier() {
    skip();
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])))) ++pos_;
    if (pos_ == start) fail("expected a name");
    return s_.substr(start, pos_ - start);
  }
  double expr() {
    double v = term();
    while (true) {
      skip();
      // A binary minus is spaced; "-2" after an operator is a number (handled in factor).
      if (pos_ + 1 < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-') && s_[pos_ + 1] == ' ') {
        const char op = s_[pos_++];
        const double r = term();
        v = tpg::apply_opcode(op == '+' ? tpg::Opcode::add : tpg::Opcode::minus, v, r);
      } else {
        return v;
      }
    }
  }
  double term() {
    double v = factor();
    while (peek('*') || peek('/')) {
      const char op = s_[pos_++];
      const double r = factor();
      v = tpg::apply_opcode(op == '*' ? tpg::Opcode::mult : tpg::Opcode::div, v, r);
    }
    return v;
  }
  double factor() {
    skip();
    if (peek('(')) {
      ++pos_;
      const double v = expr();
      expect(')');
      return v;
    }
    const char c = s_[pos_];
    if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
      if (s_.compare(pos_, 4, "-inf") == 0) {
        pos_ += 4;
        return -INFINITY;
      }
      std::size_t used = 0;
      const double v = std::stod(s_.substr(pos_), &used);
      pos_ += used;
      return v;
    }
    const std::string name = identifier();
    if (name == "inf") return INFINITY;
    if (name == "nan") return NAN;
    if (peek('(')) {
      ++pos_;
      const auto op = tpg::opcode_from_name(name);
      if (!op) fail("unknown function " + name);
      const double a = expr();
      double b = a;
      if (tpg::opcode_arity(*op) > 1) {
        expect(',');
        b = expr();
      }
      expect(')');
      return tpg::apply_opcode(*op, a, b);
    }
    if (name[0] == 's') {
      const auto it = defs_.find(name);
      if (it == defs_.end()) fail("undefined " + name);
      return it->second;
    }
    return obs_[std::stoul(name.substr(1))];
  }

  const std::string& s_;
  const double* obs_;
  std::size_t pos_ = 0;
  std::map<std::string, double> defs_;
};

// Every program of `agent` on every observation: formula value, the parsed exact text and the
// engine's bid agree bit for bit.
void check_agent(const tpg::Agent& agent, const ObservationTable& obs, const std::string& what) {
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  std::vector<double> memory = tpg::make_memory(compiled);
  const InputNames names = lidar_input_names(static_cast<std::size_t>(agent.observation_size));
  std::size_t checked = 0;
  for (std::size_t p = 0; p < agent.programs.size(); ++p) {
    const ProgramFormula f = program_formula(agent, agent.programs[p]);
    const std::string exact = formula_text(f, names, true).one_line();
    for (std::size_t i = 0; i < obs.rows(); ++i) {
      const double engine =
          tpg::run_program(compiled, compiled.programs[p], memory.data(), obs.row(i));
      const double folded = evaluate_formula(f, obs.row(i));
      ASSERT_TRUE(same_bits(folded, engine))
          << what << " P" << p << " observation " << i << ": formula " << folded << ", engine "
          << engine << "\n  " << exact;
      const double read = FormulaReader(exact, obs.row(i)).bid();
      ASSERT_TRUE(same_bits(read, engine))
          << what << " P" << p << " observation " << i << ": text reads " << read << ", engine "
          << engine << "\n  " << exact;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0u) << what;
}

TEST(Formula, FixtureFormulasGiveTheEngineBidsBitForBit) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const auto dir = tpgx::testing::gegelati_fixture_dir();
  const ObservationTable obs = read_observation_csv(dir / "observations.csv", 72);
  for (const char* name : {"gegelati_best.dot", "gegelati_full.dot", "gegelati_init.dot"})
    check_agent(explain_test::fixture_agent(name), obs, name);
}

TEST(Formula, RandomAgentsWithConstantsAndSpecialValues) {
  Rng rng(7);
  ObservationTable obs;
  obs.width = 72;
  const double specials[] = {0.0, -0.0, 1.0, 0.5, 1e300, -1e-300, NAN, INFINITY, -INFINITY};
  for (int row = 0; row < 64; ++row)
    for (int b = 0; b < 72; ++b)
      obs.values.push_back(row % 4 == 3 ? specials[rng.below(std::size(specials))]
                                        : rng.uniform01());
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    RandomAgentOptions o;
    o.max_lines = 4 + static_cast<int>(seed % 20);
    o.every_instruction = seed >= 40;  // min too
    check_agent(make_random_agent(seed, o), obs, "random agent " + std::to_string(seed));
  }
}

// A program written by hand: constants fold, x * 1 disappears, a subexpression used twice is
// named once, and the text rounds constants but the exact text keeps them.
TEST(Formula, FoldsNamesAndRounds) {
  tpg::Agent agent;
  agent.actions = {{0, ""}};
  tpg::Program p;
  p.constants = {2.5, 1.0, 0.314159, 3.0, -2.0};
  using tpg::Operand;
  const auto reg = [](std::uint16_t r) { return Operand{tpg::kRegisters, r}; };
  const auto cst = [](std::uint16_t c) { return Operand{tpg::kConstants, c}; };
  const auto obs = [](std::uint16_t b) { return Operand{tpg::kObservation, b}; };
  const auto line = [](tpg::Opcode op, std::uint8_t dest, Operand a, Operand b) {
    return tpg::Line{static_cast<std::uint8_t>(op), dest, {a, b}};
  };
  p.lines = {
      line(tpg::Opcode::minus, 1, obs(54), cst(0)),  // r1 = b54 - 2.5
      line(tpg::Opcode::mult, 2, reg(1), cst(1)),    // r2 = r1 * 1 = r1
      line(tpg::Opcode::exp, 3, reg(2), reg(0)),     // r3 = exp(r1)
      line(tpg::Opcode::max, 4, obs(18), cst(2)),    // r4 = max(b18, 0.314159)
      line(tpg::Opcode::mult, 5, reg(4), reg(3)),    // r5 = r4 * r3
      line(tpg::Opcode::add, 6, cst(3), cst(4)),     // r6 = 3 + -2 = 1 (folded)
      line(tpg::Opcode::div, 7, reg(1), reg(6)),     // r7 = r1 / 1 = r1
      line(tpg::Opcode::add, 0, reg(5), reg(7)),     // r0 = r5 + r1
      line(tpg::Opcode::cos, 9, obs(3), reg(0)),     // an intron: r9 is never read
  };
  agent.programs = {p};
  agent.teams = {{{{0, {tpg::VertexRef::kAction, 0}}}}};
  agent.roots = {{tpg::VertexRef::kTeam, 0}};
  const ProgramFormula f = program_formula(agent, agent.programs[0]);
  const InputNames names = lidar_input_names(72);
  EXPECT_EQ(formula_text(f, names, false).one_line(),
            "s1 = b54 - 2.5; bid = max(b18, 0.3142) * exp(s1) + s1");
  EXPECT_EQ(formula_text(f, names, true).one_line(),
            "s1 = b54 - 2.5; bid = max(b18, 0.314159) * exp(s1) + s1");
  EXPECT_EQ(f.inputs, (std::vector<std::uint32_t>{18, 54}));
  EXPECT_EQ(names.label(18), "b18 (fwd)");
  EXPECT_EQ(names.label(54), "b54 (back)");
  EXPECT_EQ(names.label(0), "b0 (right)");
  EXPECT_EQ(names.label(36), "b36 (left)");
  EXPECT_EQ(names.label(9), "b9 (fwd-right)");
  EXPECT_EQ(generic_input_names().label(5), "x5");
  // With previous_scan, inputs 72..143 are the scan before: b90 is beam 18 of that scan.
  const InputNames twice = lidar_input_names(72, true);
  EXPECT_EQ(twice.label(18), "b18 (fwd)");
  EXPECT_EQ(twice.label(90), "b90 (fwd, previous scan)");
  EXPECT_EQ(twice.label(143), "b143 (right, previous scan)");
}

TEST(Formula, SubtractionOfANegativeConstantReadsAsAnAddition) {
  tpg::Agent agent;
  agent.actions = {{0, ""}};
  tpg::Program p;
  p.constants = {-2.0, 4.0, 0, 0, 0};
  p.lines = {
      {static_cast<std::uint8_t>(tpg::Opcode::minus),
       1,
       {{tpg::kObservation, 2}, {tpg::kConstants, 0}}},
      {static_cast<std::uint8_t>(tpg::Opcode::minus),
       2,
       {{tpg::kConstants, 1}, {tpg::kRegisters, 1}}},
      {static_cast<std::uint8_t>(tpg::Opcode::mult),
       0,
       {{tpg::kRegisters, 2}, {tpg::kConstants, 0}}},
  };
  agent.programs = {p};
  agent.teams = {{{{0, {tpg::VertexRef::kAction, 0}}}}};
  agent.roots = {{tpg::VertexRef::kTeam, 0}};
  const ProgramFormula f = program_formula(agent, agent.programs[0]);
  // 4 - (x2 - -2) keeps its parentheses: 4 - x2 - 2 would be another sum.
  EXPECT_EQ(formula_text(f, generic_input_names(), false).bid, "(4 - (x2 + 2)) * -2");
}

}  // namespace
}  // namespace tpgx::explain
