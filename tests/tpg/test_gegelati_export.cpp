// GEGELATI export: exact files decide as the agent does (proved by importing them back and
// deciding on the fixture observations), files GEGELATI 1.4.0 cannot run exactly are refused with
// the program and line named, and a lossy file never makes GEGELATI read a constant through a
// double instruction.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/tpg/gegelati_export.hpp"
#include "core/tpg/program_analysis.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/csv.hpp"
#include "core/util/rng.hpp"
#include "tests/common/fixtures.hpp"

namespace tpgx::tpg {
namespace {

Agent imported(const std::string& text, const Agent& like) {
  GegelatiImportOptions o;
  o.nb_registers = like.nb_registers;
  o.nb_constants = like.nb_constants;
  o.observation_size = like.observation_size;
  return import_gegelati_dot_text(text, "exported", o);
}

// Decisions of every root of `a` and of the same root (teams by index) of `b` on `rows`.
int differing_decisions(const Agent& a, const Agent& b,
                        const std::vector<std::vector<double>>& rows) {
  const CompiledAgent ca = compile_agent(a), cb = compile_agent(b);
  DecisionState sa(ca), sb(cb);
  int differ = 0;
  for (const VertexRef& r : a.roots) {
    if (!r.is_team()) continue;
    for (const auto& obs : rows) {
      const Decision da = decide(ca, sa, r, obs.data()), db = decide(cb, sb, r, obs.data());
      differ += da.action_id != db.action_id || da.path_length != db.path_length;
    }
  }
  return differ;
}

std::vector<std::vector<double>> random_rows(int width, int n) {
  Rng rng(11);
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(n));
  for (auto& r : rows)
    for (int i = 0; i < width; ++i) r.push_back(rng.uniform01() < 0.2 ? 1.0 : rng.uniform01());
  return rows;
}

// root team: edge A reads beam 0 (r0 = obs[0] + r1) -> action 0; edge B -> action 1 reads beam
// 1, and has an intron line that reads constant 2 (r3 = c2 * r4).
Agent small_agent(double constant) {
  Agent a;
  a.observation_size = 4;
  a.nb_registers = 8;
  a.nb_constants = 5;
  for (int i = 0; i < 2; ++i) a.actions.push_back({i, std::to_string(i)});
  Program pa, pb;
  pa.constants.assign(5, 3.0);
  pb.constants.assign(5, constant);
  pa.lines = {{1, 0, {{kObservation, 0}, {kRegisters, 1}}}};
  pb.lines = {{2, 3, {{kConstants, 2}, {kRegisters, 4}}},
              {1, 0, {{kObservation, 1}, {kRegisters, 1}}}};
  a.programs = {pa, pb};
  a.teams.resize(1);
  a.teams[0].edges = {{0, {VertexRef::kAction, 0}}, {1, {VertexRef::kAction, 1}}};
  a.roots = compute_roots(a);
  validate_agent(a);
  return a;
}

TEST(GegelatiExport, IntronConstantReadsAreExactAndTheFileDecidesTheSame) {
  const Agent a = small_agent(7.0);
  const GegelatiExport e = export_gegelati_dot(a);
  EXPECT_TRUE(e.changes.exact());
  EXPECT_EQ(e.changes.intron_constant_reads, 1);
  EXPECT_EQ(differing_decisions(a, imported(e.text, a), random_rows(4, 300)), 0);
  EXPECT_EQ(e.text.find("2|3&1|2"), std::string::npos) << "the intron reads a register now";
  EXPECT_EQ(export_gegelati_dot(a).text, e.text) << "the same agent gives the same bytes";
}

TEST(GegelatiExport, ConstantsThatAreNotInt32AreRefusedWithTheProgramNamed) {
  try {
    export_gegelati_dot(small_agent(7.5));
    FAIL() << "a constant of 7.5 was exported";
  } catch (const GegelatiExportError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("program 1: constant 0 is 7.5"), std::string::npos) << m;
    EXPECT_NE(m.find("gegelati-1.4"), std::string::npos) << m;
  }
  const GegelatiExport lossy = export_gegelati_dot(small_agent(7.5), {true});
  EXPECT_EQ(lossy.changes.constants_rounded, 5);
  EXPECT_FALSE(lossy.changes.exact());
}

TEST(GegelatiExport, EffectiveConstantReadsAreRefusedAndLossyRemovesThem) {
  Agent a = small_agent(7.0);
  a.programs[1].lines[1].operands[1] = {kConstants, 3};  // r0 = obs[1] + c3: effective
  try {
    export_gegelati_dot(a);
    FAIL() << "an effective constant read was exported";
  } catch (const GegelatiExportError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("program 1, line 1 (add, '1|0&2|1#1|3'): operand 1 reads constant 3"),
              std::string::npos)
        << m;
  }
  const GegelatiExport lossy = export_gegelati_dot(a, {true});
  EXPECT_EQ(lossy.changes.effective_constant_reads, 1);
  const Agent back = imported(lossy.text, a);
  const std::vector<int> arity = instruction_arities(back);
  for (const Program& p : back.programs)
    for (const Line& l : p.lines)
      for (int k = 0; k < arity[l.instruction]; ++k)
        EXPECT_NE(l.operands[k].source, kConstants) << "GEGELATI would divide by zero reading it";
}

TEST(GegelatiExport, LocationsBeyondTheLargestAddressSpaceAreReducedExactly) {
  Agent a = small_agent(7.0);
  a.programs[0].lines[0].operands[0].location = 9;  // obs[9 % 4] = obs[1]; largest space is 8
  const GegelatiExport e = export_gegelati_dot(a);
  EXPECT_TRUE(e.changes.exact());
  EXPECT_EQ(e.changes.locations_reduced, 1);
  EXPECT_EQ(differing_decisions(a, imported(e.text, a), random_rows(4, 300)), 0);
}

TEST(GegelatiExport, BundledAgentsAreRefusedOrCountedNeverSilentlyChanged) {
  const Agent a = load_agent(std::string(TPGX_SOURCE_DIR) + "/examples/agents/dynamic.json");
  EXPECT_THROW(export_gegelati_dot(a), GegelatiExportError);
  const GegelatiExport lossy = export_gegelati_dot(a, {true});
  EXPECT_GT(lossy.changes.constants_rounded + lossy.changes.effective_constant_reads, 0);
}

TEST(GegelatiExport, GegelatiGraphsSurviveTheRoundTripExactly) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const auto dir = tpgx::testing::gegelati_fixture_dir();
  const ObservationTable table = read_observation_csv(dir / "observations.csv", 72);
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < table.rows(); ++i) rows.emplace_back(table.row(i), table.row(i) + 72);
  for (const char* name : {"gegelati_best.dot", "gegelati_full.dot", "gegelati_init.dot"}) {
    const Agent a = import_gegelati_dot(dir / name);
    const GegelatiExport e = export_gegelati_dot(a);
    EXPECT_TRUE(e.changes.exact()) << name;
    EXPECT_EQ(e.changes.effective_constant_reads, 0) << name;
    const Agent back = imported(e.text, a);
    EXPECT_EQ(back.roots.size(), a.roots.size()) << name;
    EXPECT_EQ(differing_decisions(a, back, rows), 0) << name;
  }
}

// GEGELATI's own decisions (tests/tpg/fixtures/gegelati_export/README.md) on files this
// exporter wrote: tpg-explain's import of each file decides as GEGELATI did, row for row.
struct GegelatiDecision {
  std::size_t root, obs;
  int action;
  std::size_t path_length;
};

std::vector<GegelatiDecision> gegelati_decisions(const std::filesystem::path& csv) {
  std::vector<GegelatiDecision> rows;
  for (const auto& cells : tpgx::testing::read_csv_rows(csv)) {
    EXPECT_EQ(cells.size(), 4u) << csv;
    if (cells.size() != 4) break;
    rows.push_back(
        {std::stoul(cells[0]), std::stoul(cells[1]), std::stoi(cells[2]), std::stoul(cells[3])});
  }
  return rows;
}

void expect_gegelati_agrees(const std::filesystem::path& dot, const ObservationTable& obs,
                            std::size_t expected_rows) {
  const Agent a = import_gegelati_dot(dot);
  const std::vector<GegelatiDecision> rows =
      gegelati_decisions(dot.parent_path() / (dot.stem().string() + ".decisions.csv"));
  ASSERT_EQ(rows.size(), expected_rows) << dot;
  const CompiledAgent c = compile_agent(a);
  DecisionState s(c);
  int differ = 0;
  for (const GegelatiDecision& g : rows) {
    ASSERT_LT(g.root, a.roots.size()) << dot;
    ASSERT_LT(g.obs, obs.rows()) << dot;
    const Decision d = decide(c, s, a.roots[g.root], obs.row(g.obs));
    differ += d.action_id != g.action || d.path_length != g.path_length;
  }
  EXPECT_EQ(differ, 0) << dot << ": decisions that differ from GEGELATI's";
}

const std::filesystem::path kExportFixtures =
    std::filesystem::path(TPGX_SOURCE_DIR) / "tests/tpg/fixtures/gegelati_export";

TEST(GegelatiExport, GegelatiDecidesOnALossyFileAsWeDo) {
  const ObservationTable forest =
      read_observation_csv(kExportFixtures / "forest_observations.csv", 72);
  expect_gegelati_agrees(kExportFixtures / "dynamic.lossy.dot", forest, 200);
}

// An agent trained here with "evolution": "gegelati-1.4" (the study's dynamic protocol, seed 1):
// it exports exactly, GEGELATI decides on the file as we do, and so as the agent itself does.
TEST(GegelatiExport, AnAgentTrainedInGegelatiModeRunsInGegelatiUnchanged) {
  const ObservationTable forest =
      read_observation_csv(kExportFixtures / "forest_observations.csv", 72);
  const Agent trained = load_agent(kExportFixtures / "gegelati_mode_dynamic.json");
  const auto dot = kExportFixtures / "gegelati_mode_dynamic.exported.dot";
  const GegelatiExport e = export_gegelati_dot(trained);
  EXPECT_EQ(e.changes.effective_constant_reads, 0);
  EXPECT_EQ(e.text, read_file(dot));  // the exporter still writes this very file
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < forest.rows(); ++i)
    rows.emplace_back(forest.row(i), forest.row(i) + 72);
  EXPECT_EQ(differing_decisions(trained, imported(e.text, trained), rows), 0);
  expect_gegelati_agrees(dot, forest, 200);
}

TEST(GegelatiExport, GegelatiDecidesOnExportedGegelatiGraphsAsWeDo) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const auto dir = tpgx::testing::gegelati_fixture_dir();
  const ObservationTable obs = read_observation_csv(dir / "observations.csv", 72);
  const std::pair<const char*, std::size_t> graphs[] = {
      {"gegelati_best", 100}, {"gegelati_full", 5600}, {"gegelati_init", 5000}};
  for (const auto& [name, rows] : graphs) {
    const auto dot = kExportFixtures / (std::string(name) + ".exported.dot");
    // The exporter still writes these very files.
    EXPECT_EQ(export_gegelati_dot(import_gegelati_dot(dir / (std::string(name) + ".dot"))).text,
              read_file(dot))
        << name;
    expect_gegelati_agrees(dot, obs, rows);
  }
}

}  // namespace
}  // namespace tpgx::tpg
