#pragma once
// An agent as a self-contained C99 library that needs only libm (docs/codegen.md): PREFIX.h,
// PREFIX.c, a host replay tool PREFIX_replay.c, a Makefile and a README. A decision is straight
// code: one labelled block per team (bids in edge order, NaN ranked -inf, ties to the last
// edge), `goto` to the winner's team, `return` of its action id. Nothing is allocated, nothing
// global is written, nothing recurses; the only state is on the caller's stack.
#include <cstdint>
#include <string>
#include <vector>

#include "codegen/c_program.hpp"
#include "core/tpg/agent.hpp"

namespace tpgx::codegen {

struct CodegenOptions {
  std::string prefix = "tpg";        // a C identifier: PREFIX_decide, PREFIX.h, ...
  std::vector<std::uint32_t> roots;  // indices into Agent::roots; emitted root k is roots[k]
  bool all_roots = false;            // PREFIX_NUM_ROOTS and PREFIX_decide_root
  bool path = false;                 // PREFIX_decide_path (and _root_path): visited vertex ids
  Precision precision = Precision::kDouble;
  std::string agent_hash;  // names the agent in the files (tpg::agent_hash)
  std::string origin;      // how that agent was obtained, for the files' comments (may be empty)
};

// What the generated code does in one team.
struct TeamPlan {
  std::uint32_t team = 0;
  std::uint32_t edges = 0;
  bool runs_bids = false;  // false when every edge leads to the same vertex: no bid can matter
  std::vector<std::uint32_t> programs;  // distinct programs with a C function it may run
  std::vector<tpg::VertexRef> next;     // distinct destinations, in edge order
};

struct GeneratedFile {
  std::string name, content;
};

struct LibraryShape {
  std::size_t teams = 0, edges = 0, programs = 0;  // what the emitted roots reach
  std::size_t program_functions = 0;               // programs written as C functions
  std::size_t constant_programs = 0;               // bids known at generation (no function)
  std::size_t unneeded_programs = 0;           // only on edges of one-destination teams (never run)
  std::size_t memoized_programs = 0;           // shared along a path: run once, then remembered
  std::size_t remembered_programs = 0;         // those and the ones on several edges of one team
  std::size_t lines = 0, effective_lines = 0;  // of the reached programs, as the engine counts
  std::size_t operations = 0, libm_calls = 0;  // of the functions written
  std::uint32_t max_path = 0;                  // most vertices a decision visits
};

struct GeneratedLibrary {
  CodegenOptions options;
  std::uint32_t agent_teams = 0;              // path ids: team t is t, action vertex a is this + a
  std::vector<tpg::VertexRef> root_vertices;  // emitted root k
  std::vector<TeamPlan> plans;                // reached teams, sources first
  std::vector<CProgram> programs;             // reached programs, by program index
  LibraryShape shape;
  std::vector<GeneratedFile> files;
};

// Generates the library. Throws tpgx::ConfigError for a prefix that is not a C identifier or a
// root index out of range; the agent must be valid.
GeneratedLibrary generate_c_library(const tpg::Agent& agent, const CodegenOptions& options);

// The file named `name` of the library (throws std::out_of_range when absent).
const std::string& library_file(const GeneratedLibrary& library, const std::string& name);

// PREFIX in upper case, for macros (TPG_NUM_ROOTS).
std::string macro_prefix(const std::string& prefix);

}  // namespace tpgx::codegen
