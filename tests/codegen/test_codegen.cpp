// The generated C against the engine: literals and folding exact, the same bytes for the same
// agent, and — compiled with gcc and clang (-std=c99 -Wall -Wextra -Werror -pedantic) in this
// test's build folder — the same actions, paths and programs run as the engine on random agents
// (special values included) and on every root of the GEGELATI fixtures. Also the worst-case
// figures and the Cortex-M4 build.
#include <gtest/gtest.h>

#include <bit>
#include <cstdlib>
#include <limits>

#include "codegen/cost.hpp"
#include "codegen/prepare.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/tpg/interpreter.hpp"
#include "core/util/json_config.hpp"
#include "core/util/rng.hpp"
#include "testkit/synthetic_agent.hpp"
#include "tests/codegen/codegen_testing.hpp"

namespace tpgx::codegen {
namespace {

namespace fs = std::filesystem;

using namespace codegen_test;

// Parses what c_literal writes, independently of it (strtod reads C99 hexadecimal floats).
double parse_literal(std::string text, Precision precision) {
  if (precision == Precision::kFloat && !text.empty() && text.back() == 'f' &&
      text.find("INFINITY") == std::string::npos)
    text.pop_back();
  if (text.size() > 3 && text.rfind("(-", 0) == 0 && text.back() == ')')
    return -parse_literal(text.substr(2, text.size() - 3), precision);
  if (text == "INFINITY") return std::numeric_limits<double>::infinity();
  if (text == "NAN") return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << text;
  return v;
}

TEST(CLiteral, ReadsBackBitForBit) {
  Rng rng(11);
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                0.1,
                                1e-310,
                                -4.9e-324,
                                1e308,
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity()};
  for (int i = 0; i < 2000; ++i) values.push_back(std::bit_cast<double>(rng()));
  for (double v : values) {
    if (std::isnan(v)) {
      EXPECT_TRUE(std::isnan(parse_literal(c_literal(v, Precision::kDouble), Precision::kDouble)));
      continue;
    }
    EXPECT_EQ(std::bit_cast<std::uint64_t>(
                  parse_literal(c_literal(v, Precision::kDouble), Precision::kDouble)),
              std::bit_cast<std::uint64_t>(v))
        << c_literal(v, Precision::kDouble);
    const float f = static_cast<float>(v);
    EXPECT_EQ(std::bit_cast<std::uint32_t>(static_cast<float>(
                  parse_literal(c_literal(v, Precision::kFloat), Precision::kFloat))),
              std::bit_cast<std::uint32_t>(f))
        << c_literal(v, Precision::kFloat);
  }
}

// A program whose bid is known at generation has the engine's bid on any observation.
TEST(CProgram, KnownBidsAreTheEnginesBids) {
  std::size_t constant = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    testkit::RandomAgentOptions o;
    o.max_lines = 12;
    const tpg::Agent agent = testkit::make_random_agent(seed, o);
    const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
    std::vector<double> memory = tpg::make_memory(compiled);
    Rng rng(seed);
    std::vector<double> observation(72);
    for (double& x : observation) x = rng.uniform(-5, 5);
    for (std::uint32_t p = 0; p < agent.programs.size(); ++p) {
      const CProgram c = emit_program(agent, p, "t", Precision::kDouble);
      EXPECT_EQ(c.effective_lines, compiled.programs[p].line_count);
      if (!c.constant) {
        EXPECT_NE(c.definition.find("in["), std::string::npos);
        continue;
      }
      ++constant;
      const double engine =
          tpg::run_program(compiled, compiled.programs[p], memory.data(), observation.data());
      if (std::isnan(engine))
        EXPECT_TRUE(std::isnan(c.constant_bid)) << "seed " << seed << " program " << p;
      else
        EXPECT_EQ(std::bit_cast<std::uint64_t>(engine),
                  std::bit_cast<std::uint64_t>(c.constant_bid))
            << "seed " << seed << " program " << p;
    }
  }
  EXPECT_GT(constant, 10u);  // the check above did run
}

CodegenOptions all_roots_options(const tpg::Agent& agent, const std::string& prefix) {
  CodegenOptions o;
  o.prefix = prefix;
  for (std::uint32_t r = 0; r < agent.roots.size(); ++r) o.roots.push_back(r);
  o.all_roots = true;
  o.path = true;
  o.agent_hash = tpg::agent_hash(agent);
  return o;
}

TEST(Codegen, TheSameAgentGivesTheSameBytes) {
  const tpg::Agent agent = testkit::make_random_agent(3);
  const GeneratedLibrary a = generate_c_library(agent, all_roots_options(agent, "drone"));
  const tpg::Agent reloaded = tpg::agent_from_json(tpg::agent_to_json(agent), "memory");
  const GeneratedLibrary b = generate_c_library(reloaded, all_roots_options(reloaded, "drone"));
  ASSERT_EQ(a.files.size(), b.files.size());
  for (std::size_t i = 0; i < a.files.size(); ++i) {
    EXPECT_EQ(a.files[i].name, b.files[i].name);
    EXPECT_EQ(a.files[i].content, b.files[i].content) << a.files[i].name;
    // No path of this machine leaks into the output.
    EXPECT_EQ(a.files[i].content.find(TPGX_SOURCE_DIR), std::string::npos) << a.files[i].name;
    EXPECT_EQ(a.files[i].content.find(TPGX_TEST_BUILD_DIR), std::string::npos);
  }
  EXPECT_NO_THROW(library_file(a, "drone.c"));
  EXPECT_NE(library_file(a, "drone.h").find("int drone_decide_root_path("), std::string::npos);
}

TEST(Codegen, RejectsPrefixesThatAreNotCIdentifiers) {
  const tpg::Agent agent = testkit::make_random_agent(3);
  for (const char* bad : {"", "9lives", "has space", "a-b", "__x", "_Upper", "x/y"})
    EXPECT_THROW(generate_c_library(agent, all_roots_options(agent, bad)), ConfigError) << bad;
  CodegenOptions o = all_roots_options(agent, "ok");
  o.roots = {static_cast<std::uint32_t>(agent.roots.size())};
  EXPECT_THROW(generate_c_library(agent, o), ConfigError);
}

// Observations a flight controller should never send, with the ones it does.
ObservationTable hostile_observations(std::uint64_t seed, std::size_t rows) {
  ObservationTable t;
  t.width = 72;
  Rng rng(seed);
  const double special[] = {0.0,
                            -0.0,
                            1.0,
                            -1.0,
                            std::numeric_limits<double>::quiet_NaN(),
                            std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(),
                            1e300,
                            -1e300,
                            5e-324,
                            710.0,
                            -745.5};
  for (std::size_t i = 0; i < rows * 72; ++i) {
    const double u = rng.uniform01();
    if (u < 0.5)
      t.values.push_back(rng.uniform01());
    else if (u < 0.7)
      t.values.push_back(rng.uniform(-50, 50));
    else
      t.values.push_back(special[rng.below(std::size(special))]);
  }
  return t;
}

std::string tagged_prefix(std::uint64_t i) { return "rnd" + std::to_string(i); }

TEST(Codegen, RandomAgentsDecideAsTheEngineWithGccAndClang) {
  TPGX_REQUIRE_HOST_COMPILERS();
  constexpr std::uint64_t kAgents = 8;
  std::vector<tpg::Agent> agents;
  std::vector<GeneratedLibrary> libs;
  std::vector<WorstCase> worst;
  std::size_t rows = 0, constant_programs = 0, memoized = 0;
  for (std::uint64_t seed = 0; seed < kAgents; ++seed) {
    testkit::RandomAgentOptions o;
    o.teams = 3 + static_cast<int>(seed % 7);
    o.max_lines = 3 + static_cast<int>(seed % 10);
    o.shared_program = 0.4;
    o.every_instruction = seed % 2 == 1;  // min too
    agents.push_back(testkit::make_random_agent(500 + seed, o));
    libs.push_back(
        generate_c_library(agents.back(), all_roots_options(agents.back(), tagged_prefix(seed))));
    constant_programs += libs.back().shape.constant_programs;
    memoized += libs.back().shape.memoized_programs;
    worst.push_back(worst_case(libs.back()));
    const WorstCase bound = worst_case(libs.back(), 0);  // the longest-path bound only
    ASSERT_TRUE(worst.back().exact);
    EXPECT_FALSE(bound.exact);
    EXPECT_GE(bound.worst.programs, worst.back().worst.programs);
    EXPECT_GE(bound.worst.arithmetic_lines, worst.back().worst.arithmetic_lines);
    EXPECT_GE(bound.worst.libm_calls, worst.back().worst.libm_calls);
    EXPECT_EQ(worst.back().worst.teams, bound.worst.teams);
  }
  std::vector<const GeneratedLibrary*> all;
  for (const GeneratedLibrary& lib : libs) all.push_back(&lib);
  for (const std::string& cc : host_compilers()) {
    const auto exe = build_driver(all, cc, build_folder(fs::path(cc).filename().string()));
    for (std::size_t i = 0; i < kAgents; ++i) {
      const ObservationTable obs = hostile_observations(i, 300);
      const auto by_root = run_driver(exe, obs, libs[i], i);
      const tpg::Agent& agent = agents[i];
      for (std::size_t k = 0; k < agent.roots.size(); ++k) {
        rows += expect_same_as_engine(by_root[k], obs, libs[i], k, agent, agent.roots[k], agent,
                                      cc + " agent " + std::to_string(i));
        for (const auto& r : by_root[k]) {
          EXPECT_LE(r.programs.size(), worst[i].worst.programs);
          EXPECT_LE(r.path.size(), libs[i].shape.max_path);
        }
      }
    }
  }
  EXPECT_GT(rows, 4000u);
  EXPECT_GT(constant_programs, 0u);  // folding was exercised
  EXPECT_GT(memoized, 0u);           // so were programs shared along a path
}

TEST(Codegen, AgentsWhoseRootsAreActionsCompile) {
  TPGX_REQUIRE_HOST_COMPILERS();
  tpg::Agent agent;
  agent.actions = {{7, "seven"}, {3, "three"}};
  agent.roots = tpg::compute_roots(agent);
  ASSERT_EQ(agent.roots.size(), 2u);
  const GeneratedLibrary lib = generate_c_library(agent, all_roots_options(agent, "bare"));
  const ObservationTable obs = hostile_observations(1, 5);
  for (const std::string& cc : host_compilers()) {
    const auto exe = build_driver(lib, cc, build_folder(fs::path(cc).filename().string()));
    const auto by_root = run_driver(exe, obs, lib);
    for (std::size_t k = 0; k < 2; ++k)
      expect_same_as_engine(by_root[k], obs, lib, k, agent, agent.roots[k], agent, cc);
  }
}

// Every root of GEGELATI's graphs on GEGELATI's observations: GEGELATI's recorded action and
// path length, and the engine's path, from C compiled by gcc and by clang.
void check_fixture(const std::string& name) {
  const auto dir = tpgx::testing::gegelati_fixture_dir();
  const tpg::Agent agent = tpg::import_gegelati_dot(dir / ("gegelati_" + name + ".dot"));
  const ObservationTable obs = read_observation_csv(dir / "observations.csv", 72);
  const auto expected = tpgx::testing::read_csv_rows(dir / ("expected_" + name + ".csv"));
  const GeneratedLibrary lib = generate_c_library(agent, all_roots_options(agent, "gegelati"));
  for (const std::string& cc : host_compilers()) {
    const auto exe = build_driver(lib, cc, build_folder(fs::path(cc).filename().string()));
    std::size_t rows = 0, gegelati_mismatches = 0;
    const auto by_root = run_driver(exe, obs, lib);
    for (std::size_t k = 0; k < agent.roots.size(); ++k) {
      const auto& runs = by_root[k];
      rows +=
          expect_same_as_engine(runs, obs, lib, k, agent, agent.roots[k], agent, cc + " " + name);
      for (const auto& row : expected) {
        if (std::stoul(row[0]) != k) continue;
        const std::size_t o = std::stoul(row[1]);
        if (o >= runs.size() || runs[o].action != std::stoi(row[2]) ||
            runs[o].path.size() != std::stoul(row[3]))
          ++gegelati_mismatches;
      }
    }
    EXPECT_EQ(rows, expected.size()) << cc << " " << name;
    EXPECT_EQ(gegelati_mismatches, 0u) << cc << " " << name;
  }
}

TEST(CodegenFixtures, FullGraphEveryRoot) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  TPGX_REQUIRE_HOST_COMPILERS();
  check_fixture("full");
}
TEST(CodegenFixtures, BestGraph) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  TPGX_REQUIRE_HOST_COMPILERS();
  check_fixture("best");
}
TEST(CodegenFixtures, InitGraphEveryRoot) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  TPGX_REQUIRE_HOST_COMPILERS();
  check_fixture("init");
}

// The report's figures for a graph small enough to count by hand (GEGELATI's best graph: T1
// has 5 edges, one to T0, which has 5 edges; programs 0, 3 and 5 have constant bids).
TEST(CodegenFixtures, BestGraphFiguresAreTheHandCount) {
  TPGX_REQUIRE_GEGELATI_FIXTURES();
  const tpg::Agent agent =
      tpg::import_gegelati_dot(tpgx::testing::gegelati_fixture_dir() / "gegelati_best.dot");
  const GeneratedLibrary lib = generate_c_library(agent, all_roots_options(agent, "best"));
  EXPECT_EQ(lib.shape.teams, 2u);
  EXPECT_EQ(lib.shape.edges, 10u);
  EXPECT_EQ(lib.shape.max_path, 3u);
  const WorstCase w = worst_case(lib);
  EXPECT_TRUE(w.exact);
  EXPECT_EQ(w.paths, 7u);  // T1's 4 actions, and T0's 3 distinct actions
  EXPECT_EQ(w.worst.teams, 2u);
  // Every function of both teams runs on the path through T0 (the known bids run nothing).
  EXPECT_EQ(w.worst.programs, lib.shape.program_functions);
  std::uint64_t libm = 0, arithmetic = 0;
  for (const CProgram& p : lib.programs) {
    libm += p.libm_calls;
    arithmetic += p.operations - p.libm_calls;
  }
  EXPECT_EQ(w.worst.libm_calls, libm);
  EXPECT_EQ(w.worst.arithmetic_lines, arithmetic);
}

TEST(CodegenCortexM4, CompilesStrictlyAndIsSized) {
  if (!*TPGX_TEST_ARM_GCC) GTEST_SKIP() << "arm-none-eabi-gcc not found";
  const tpg::Agent agent = testkit::make_random_agent(8);
  for (Precision precision : {Precision::kDouble, Precision::kFloat}) {
    CodegenOptions o = all_roots_options(agent, "m4");
    o.precision = precision;
    const GeneratedLibrary lib = generate_c_library(agent, o);
    const auto build = build_for_cortex_m4(lib, TPGX_TEST_ARM_GCC);
    ASSERT_TRUE(build.has_value());
    EXPECT_GT(build->text, 100u);
    EXPECT_EQ(build->data + build->bss, 0u);  // no globals
    EXPECT_GT(build->stack, 0u);
    ASSERT_TRUE(build->linked_code.has_value()) << "newlib (libnewlib-arm-none-eabi) missing?";
    EXPECT_GT(*build->linked_code, build->text);  // libm and the soft-float routines come along
  }
}

TEST(CodegenFloat, CompilesStrictlyWithGccAndClang) {
  TPGX_REQUIRE_HOST_COMPILERS();
  const tpg::Agent agent = testkit::make_random_agent(9);
  CodegenOptions o = all_roots_options(agent, "single");
  o.precision = Precision::kFloat;
  const GeneratedLibrary lib = generate_c_library(agent, o);
  EXPECT_NE(library_file(lib, "single.c").find("float"), std::string::npos);
  for (const std::string& cc : host_compilers()) {
    const fs::path dir = build_folder(fs::path(cc).filename().string());
    write_library_files(lib, dir);
    EXPECT_NO_THROW(build_replay(lib, dir, cc)) << cc;
  }
}

// --prune exact keeps the roots, in order, and shrinks what they reach.
TEST(CodegenPrepare, PruningKeepsTheChosenRootsInOrder) {
  const tpg::Agent agent = testkit::make_random_agent(21);
  std::vector<std::uint32_t> roots;
  for (std::uint32_t r = agent.roots.size(); r-- > 0;) roots.push_back(r);
  const PreparedAgent plain = prepare_agent(agent, roots, false);
  EXPECT_EQ(plain.roots, roots);
  EXPECT_TRUE(plain.agent.same_graph(agent));
  const PreparedAgent pruned = prepare_agent(agent, roots, true);
  ASSERT_EQ(pruned.agent.roots.size(), roots.size());
  EXPECT_LE(pruned.reached_pruned.effective_lines, pruned.reached.effective_lines);
  EXPECT_EQ(explain::measure(pruned.agent).teams, pruned.reached_pruned.teams);
  EXPECT_THROW(prepare_agent(agent, {static_cast<std::uint32_t>(agent.roots.size())}, false),
               ConfigError);
}

}  // namespace
}  // namespace tpgx::codegen
