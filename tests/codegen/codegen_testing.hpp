#pragma once
// Shared by the codegen tests: the system's C compilers, a test-owned driver compiled with the
// generated library in this test's build folder, and the engine's own account of the same
// decisions (action, path of vertex ids, programs it runs), to compare bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "codegen/c_library.hpp"
#include "codegen/toolchain.hpp"
#include "codegen/verify.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/util/csv.hpp"
#include "tests/common/fixtures.hpp"

namespace tpgx::codegen::codegen_test {

namespace fs = std::filesystem;

// The system compilers the generated code must compile with (found by CMake).
inline std::vector<std::string> host_compilers() {
  std::vector<std::string> cc;
  for (const char* c : {TPGX_TEST_GCC, TPGX_TEST_CLANG})
    if (*c) cc.emplace_back(c);
  return cc;
}
// Skips without both compilers, except in CI (TPGX_REQUIRE_FIXTURES), where it fails.
#define TPGX_REQUIRE_HOST_COMPILERS()                                                           \
  do {                                                                                          \
    if (::tpgx::codegen::codegen_test::host_compilers().size() < 2) {                           \
      if (::tpgx::testing::fixtures_required())                                                 \
        FAIL() << "gcc and clang are required (TPGX_REQUIRE_FIXTURES) but not both were found"; \
      GTEST_SKIP() << "gcc and clang are both needed (found: '" TPGX_TEST_GCC                   \
                      "', '" TPGX_TEST_CLANG "')";                                              \
    }                                                                                           \
  } while (0)

// A fresh folder for one test's build, inside the test's build folder (kept for inspection).
inline fs::path build_folder(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::path(TPGX_TEST_BUILD_DIR) / "generated" /
                 (std::string(info->test_suite_name()) + "." + info->name()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The driver of one or more libraries (generated with all_roots and path, distinct prefixes,
// one observation size): reads raw doubles (observations) from argv[1] and decides, for library
// argv[2], from every root in [argv[3], argv[4]) through both PREFIX_decide_root and
// PREFIX_decide_root_path; prints per root and observation "action;path ids;programs run" (the
// programs through the PREFIX_ON_PROGRAM hook). One compile and one run serve many checks.
inline std::string driver_source(const std::vector<const GeneratedLibrary*>& libs) {
  std::ostringstream s;
  s << "#include <stdio.h>\n#include <stdlib.h>\n";
  for (const GeneratedLibrary* lib : libs) s << "#include \"" << lib->options.prefix << ".h\"\n";
  const std::string P0 = macro_prefix(libs.front()->options.prefix);
  s << "typedef int (*decide_fn)(int, const double*);\n"
    << "typedef int (*path_fn)(int, const double*, int*, int*);\n"
    << "static const decide_fn decide[] = {";
  for (const GeneratedLibrary* lib : libs) s << lib->options.prefix << "_decide_root, ";
  s << "};\nstatic const path_fn decide_path[] = {";
  for (const GeneratedLibrary* lib : libs) s << lib->options.prefix << "_decide_root_path, ";
  s << "};\nstatic int runs[4096];\nstatic int run_count;\n"
    << "void tpgx_test_on_program(int program) {\n"
    << "  if (run_count < 4096) runs[run_count] = program;\n  ++run_count;\n}\n"
    << "int main(int argc, char** argv) {\n"
    << "  double x[" << P0 << "_OBSERVATION_SIZE];\n"
    << "  FILE* f;\n  int lib, begin, end, root, j;\n"
    << "  if (argc != 5 || !(f = fopen(argv[1], \"rb\"))) return 2;\n"
    << "  lib = atoi(argv[2]);\n  begin = atoi(argv[3]);\n  end = atoi(argv[4]);\n"
    << "  if (lib < 0 || lib >= (int)(sizeof decide / sizeof decide[0])) return 2;\n"
    << "  for (root = begin; root < end; ++root) {\n"
    << "    rewind(f);\n"
    << "    while (fread(x, sizeof x[0], " << P0 << "_OBSERVATION_SIZE, f) == " << P0
    << "_OBSERVATION_SIZE) {\n"
    << "      int path[4096], length = 0, plain, traced;\n"
    << "      plain = decide[lib](root, x);\n"
    << "      run_count = 0;\n"
    << "      traced = decide_path[lib](root, x, path, &length);\n"
    << "      if (plain != traced) return 3;\n"
    << "      printf(\"%d;\", traced);\n"
    << "      for (j = 0; j < length; ++j) printf(\"%d \", path[j]);\n"
    << "      printf(\";\");\n"
    << "      for (j = 0; j < run_count && j < 4096; ++j) printf(\"%d \", runs[j]);\n"
    << "      printf(\"%s\\n\", run_count > 4096 ? \"overflow\" : \"\");\n"
    << "    }\n  }\n  fclose(f);\n  return 0;\n}\n";
  return s.str();
}

// Writes the libraries and the driver into `dir` and compiles them together with `cc`, the
// strict flags and -O2 (one compiler run). Returns the driver's path.
inline fs::path build_driver(const std::vector<const GeneratedLibrary*>& libs,
                             const std::string& cc, const fs::path& dir) {
  std::ofstream(dir / "driver.c") << driver_source(libs);
  std::ofstream(dir / "hook.h") << "void tpgx_test_on_program(int program);\n";
  fs::path exe = dir / "driver";
  std::vector<std::string> argv{cc,        "-std=c99", "-Wall",
                                "-Wextra", "-Werror",  "-pedantic",
                                "-O2",     "-include", (dir / "hook.h").string()};
  for (const GeneratedLibrary* lib : libs) {
    EXPECT_EQ(lib->options.path && lib->options.all_roots, true) << lib->options.prefix;
    write_library_files(*lib, dir);
    argv.push_back("-D" + macro_prefix(lib->options.prefix) +
                   "_ON_PROGRAM(p)=tpgx_test_on_program(p)");
  }
  argv.push_back((dir / "driver.c").string());
  for (const GeneratedLibrary* lib : libs)
    argv.push_back((dir / (lib->options.prefix + ".c")).string());
  for (const char* tail : {"-o", exe.c_str(), "-lm"}) argv.emplace_back(tail);
  const ProcessResult r = run_process(argv);
  EXPECT_EQ(r.exit_status, 0) << cc << " failed:\n" << r.err;
  return exe;
}
inline fs::path build_driver(const GeneratedLibrary& lib, const std::string& cc,
                             const fs::path& dir) {
  return build_driver(std::vector<const GeneratedLibrary*>{&lib}, cc, dir);
}

struct CRun {
  int action = -1;
  std::vector<int> path, programs;
};

// Runs the driver on every row of `table` from roots [begin, end) of library `lib` (its index
// in build_driver's list). Result [k - begin][row].
inline std::vector<std::vector<CRun>> run_driver_roots(const fs::path& exe,
                                                       const ObservationTable& table,
                                                       std::size_t lib, std::size_t begin,
                                                       std::size_t end) {
  const fs::path input = exe.parent_path() / ("observations_" + std::to_string(lib) + ".bin");
  {
    std::ofstream out(input, std::ios::binary);
    out.write(reinterpret_cast<const char*>(table.values.data()),
              static_cast<std::streamsize>(table.values.size() * sizeof(double)));
  }
  const ProcessResult r = run_process({exe.string(), input.string(), std::to_string(lib),
                                       std::to_string(begin), std::to_string(end)});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  std::vector<std::vector<CRun>> roots(end - begin);
  std::istringstream lines(r.out);
  std::string line;
  for (std::size_t n = 0; std::getline(lines, line); ++n) {
    CRun c;
    std::vector<std::string> parts;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ';')) parts.push_back(cell);
    parts.resize(3);
    c.action = std::stoi(parts[0]);
    std::istringstream path(parts[1]), programs(parts[2]);
    for (int id; path >> id;) c.path.push_back(id);
    for (int id; programs >> id;) c.programs.push_back(id);
    const std::size_t k = table.rows() ? n / table.rows() : 0;
    if (k < roots.size()) roots[k].push_back(std::move(c));
  }
  return roots;
}

// The driver's decisions from every root of library `lib` (the only one by default).
inline std::vector<std::vector<CRun>> run_driver(const fs::path& exe, const ObservationTable& table,
                                                 const GeneratedLibrary& library,
                                                 std::size_t lib = 0) {
  return run_driver_roots(exe, table, lib, 0, library.root_vertices.size());
}

// What the generated code must run in a decision: every program whose bid is not known at
// generation on an edge of a visited team whose edges lead to more than one vertex, once.
struct ExpectedRuns : tpg::NullObserver {
  const tpg::Agent* agent = nullptr;
  std::vector<char> bids_matter;  // per team: its edges lead to more than one vertex
  std::vector<char> computed;     // per program: its bid is computed at run time
  std::set<int> programs;
  ExpectedRuns(const tpg::Agent& a, const GeneratedLibrary& lib)
      : agent(&a), bids_matter(a.teams.size(), 0), computed(a.programs.size(), 0) {
    for (std::size_t t = 0; t < a.teams.size(); ++t)
      for (const tpg::Edge& e : a.teams[t].edges)
        if (!(e.destination == a.teams[t].edges[0].destination)) bids_matter[t] = 1;
    for (const CProgram& p : lib.programs) computed[p.program] = !p.constant;
  }
  void on_team(std::uint32_t team) {
    if (!bids_matter[team]) return;
    for (const tpg::Edge& e : agent->teams[team].edges)
      if (computed[e.program]) programs.insert(static_cast<int>(e.program));
  }
};

// Compares the driver's decisions from library root k with the engine: the action of the
// reference agent (from reference_root), the path on the generated-from agent, and the
// programs run (each at most once, exactly the expected ones). Returns the rows compared.
inline std::size_t expect_same_as_engine(const std::vector<CRun>& runs,
                                         const ObservationTable& table, const GeneratedLibrary& lib,
                                         std::size_t k, const tpg::Agent& reference,
                                         tpg::VertexRef reference_root,
                                         const tpg::Agent& generated_from,
                                         const std::string& what) {
  EXPECT_EQ(runs.size(), table.rows()) << what;
  const tpg::CompiledAgent ref = tpg::compile_agent(reference);
  const tpg::CompiledAgent gen = tpg::compile_agent(generated_from);
  tpg::DecisionState ref_state(ref), gen_state(gen);
  ExpectedRuns expected(generated_from, lib);
  std::size_t failures = 0;
  for (std::size_t i = 0; i < runs.size() && i < table.rows(); ++i) {
    const tpg::Decision d = tpg::decide(ref, ref_state, reference_root, table.row(i));
    const PathDecision p = engine_path_decision(gen, gen_state, lib.root_vertices[k], table.row(i));
    expected.programs.clear();
    tpg::decide(gen, gen_state, lib.root_vertices[k], table.row(i), expected);
    const std::set<int> ran(runs[i].programs.begin(), runs[i].programs.end());
    const bool ok = runs[i].action == d.action_id && runs[i].path == p.path &&
                    ran.size() == runs[i].programs.size() && ran == expected.programs;
    if (!ok && ++failures <= 3)
      ADD_FAILURE() << what << ": root " << k << ", observation " << i << ": C action "
                    << runs[i].action << " (engine " << d.action_id << "), C path length "
                    << runs[i].path.size() << " (engine " << p.path.size() << "), C ran "
                    << runs[i].programs.size() << " programs (" << ran.size()
                    << " distinct, expected " << expected.programs.size() << ")";
  }
  EXPECT_EQ(failures, 0u) << what << ": root " << k;
  return std::min(runs.size(), table.rows());
}

}  // namespace tpgx::codegen::codegen_test
