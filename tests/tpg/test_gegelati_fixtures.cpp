// GEGELATI compatibility: importing GEGELATI's .dot files and deciding on its observations gives
// exactly GEGELATI's recorded decisions, and every program's raw result equals its bid, bit for
// bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <deque>
#include <set>

#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/tpg/program_analysis.hpp"
#include "core/util/csv.hpp"
#include "tests/common/fixtures.hpp"

namespace tpgx::tpg {
namespace {

using tpgx::testing::gegelati_fixture_dir;
using tpgx::testing::read_csv_rows;

void check_expected(const std::string& name) {
  const auto dir = gegelati_fixture_dir();
  const Agent agent = import_gegelati_dot(dir / ("gegelati_" + name + ".dot"));
  const auto roots_csv = read_csv_rows(dir / ("roots_" + name + ".csv"));
  ASSERT_EQ(agent.roots.size(), roots_csv.size());
  const ObservationTable obs = read_observation_csv(dir / "observations.csv", 72);
  ASSERT_EQ(obs.rows(), 500u);
  const CompiledAgent compiled = compile_agent(agent);
  DecisionState state(compiled);
  const auto rows = read_csv_rows(dir / ("expected_" + name + ".csv"));
  ASSERT_EQ(rows.size(), agent.roots.size() * obs.rows());
  std::size_t mismatches = 0;
  for (const auto& row : rows) {
    const std::size_t root = std::stoul(row[0]), o = std::stoul(row[1]);
    const int action = std::stoi(row[2]);
    const std::uint32_t length = static_cast<std::uint32_t>(std::stoul(row[3]));
    const Decision d = decide(compiled, state, agent.roots.at(root), obs.row(o));
    if (d.action_id != action || d.path_length != length) {
      if (++mismatches <= 5)
        ADD_FAILURE() << name << ": root " << root << " obs " << o << ": got action " << d.action_id
                      << " length " << d.path_length << ", GEGELATI " << action << " length "
                      << length;
    }
  }
  EXPECT_EQ(mismatches, 0u) << name;
}

TEST(GegelatiFixtures, FullGraphDecisionsMatch) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  check_expected("full");
}
TEST(GegelatiFixtures, BestGraphDecisionsMatch) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  check_expected("best");
}
TEST(GegelatiFixtures, InitGraphDecisionsMatch) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  check_expected("init");
}

TEST(GegelatiFixtures, ImportedSizesMatchTheReadme) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const auto dir = gegelati_fixture_dir();
  struct Expect {
    const char* name;
    std::size_t roots, teams, actions, edges, programs;
  };
  for (const Expect& e : {Expect{"full", 56, 42, 40, 194, 97}, Expect{"best", 1, 2, 7, 10, 10},
                          Expect{"init", 50, 50, 40, 126, 100}}) {
    const Agent a = import_gegelati_dot(dir / (std::string("gegelati_") + e.name + ".dot"));
    std::size_t edges = 0;
    for (const Team& t : a.teams) edges += t.edges.size();
    EXPECT_EQ(a.roots.size(), e.roots) << e.name;
    EXPECT_EQ(a.teams.size(), e.teams) << e.name;
    EXPECT_EQ(a.actions.size(), e.actions) << e.name;
    EXPECT_EQ(edges, e.edges) << e.name;
    EXPECT_EQ(a.programs.size(), e.programs) << e.name;
  }
}

TEST(GegelatiFixtures, EffectiveLineAverageMatchesTheReadme) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const Agent a = import_gegelati_dot(gegelati_fixture_dir() / "gegelati_full.dot");
  double lines = 0, effective = 0;
  for (const Program& p : a.programs) {
    lines += static_cast<double>(p.lines.size());
    effective += analyse_program(a, p).effective_count;
  }
  EXPECT_NEAR(lines / static_cast<double>(a.programs.size()), 53.75, 0.005);
  EXPECT_NEAR(effective / static_cast<double>(a.programs.size()), 2.81, 0.005);
}

// Runs every line, introns included (as the README's Python check does), straight from the Agent.
double run_all_lines(const Agent& a, const Program& p, const double* obs) {
  std::vector<double> reg(static_cast<std::size_t>(a.nb_registers), 0.0);
  const auto ops = instruction_opcodes(a);
  auto read = [&](const Operand& o) {
    switch (o.source) {
      case kRegisters:
        return reg[o.location % a.nb_registers];
      case kConstants:
        return p.constants[o.location % a.nb_constants];
      default:
        return obs[o.location % a.observation_size];
    }
  };
  for (const Line& l : p.lines) {
    const Opcode op = ops[l.instruction];
    const double x = read(l.operands[0]);
    const double y = opcode_arity(op) > 1 ? read(l.operands[1]) : 0.0;
    reg[l.destination] = apply_opcode(op, x, y);
  }
  return reg[0];
}

bool same_bits(double x, double y) {
  if (std::isnan(x) && std::isnan(y)) return true;
  return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}

TEST(GegelatiFixtures, BestProgramBidsAreBitExact) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const auto dir = gegelati_fixture_dir();
  const Agent agent = import_gegelati_dot(dir / "gegelati_best.dot");
  ASSERT_EQ(agent.roots.size(), 1u);
  // program_order: breadth-first from the root, each program numbered when first met.
  std::vector<std::uint32_t> order;
  std::set<std::uint32_t> seen_programs, seen_teams{agent.roots[0].index};
  std::deque<std::uint32_t> queue{agent.roots[0].index};
  while (!queue.empty()) {
    const std::uint32_t t = queue.front();
    queue.pop_front();
    for (const Edge& e : agent.teams[t].edges) {
      if (seen_programs.insert(e.program).second) order.push_back(e.program);
      if (e.destination.is_team() && seen_teams.insert(e.destination.index).second)
        queue.push_back(e.destination.index);
    }
  }
  ASSERT_EQ(order.size(), 10u);
  const ObservationTable obs = read_observation_csv(dir / "observations.csv", 72);
  const CompiledAgent compiled = compile_agent(agent);
  std::vector<double> memory = make_memory(compiled);
  const auto rows = read_csv_rows(dir / "bids_best.csv");
  ASSERT_EQ(rows.size(), 5000u);
  for (const auto& row : rows) {
    const std::size_t k = std::stoul(row[0]), o = std::stoul(row[1]);
    const double expected = std::strtod(row[2].c_str(), nullptr);
    const double engine =
        run_program(compiled, compiled.programs[order[k]], memory.data(), obs.row(o));
    const double reference = run_all_lines(agent, agent.programs[order[k]], obs.row(o));
    ASSERT_TRUE(same_bits(engine, expected))
        << "program " << k << " obs " << o << ": " << engine << " vs " << expected;
    ASSERT_TRUE(same_bits(reference, expected)) << "program " << k << " obs " << o;
  }
}

}  // namespace
}  // namespace tpgx::tpg
