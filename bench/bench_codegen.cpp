// Generated C (codegen/, compiled -O2 at build time) against the interpreter on the same
// observations, single thread: decisions per second over every root x every observation, on
// GEGELATI's full graph (its 500 fixture observations; every root, and its root teams only) and
// on the bundled agents (the observations of their first 20 traced episodes), plain and pruned
// with the exact tier. BM_FloatDisagreement counts how often the --float variant chooses
// another action than the double engine on those observations (a measurement, not a speed).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "bench/libm_calls.hpp"
#include "codegen/c_program.hpp"
#include "codegen/prepare.hpp"
#include "codegen/verify.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/tpg/program_analysis.hpp"
#include "core/util/csv.hpp"

#include "dynamic/dynamic.h"
#include "dynamic_float/dynamic_float.h"
#include "dynamic_pruned/dynamic_pruned.h"
#include "static100/static100.h"
#include "static100_float/static100_float.h"
#include "static100_pruned/static100_pruned.h"
#include "static50/static50.h"
#include "static50_float/static50_float.h"
#include "static50_pruned/static50_pruned.h"
#if TPGX_BENCH_GEGELATI_FULL
#include "gegelati_full/gegelati_full.h"
#include "gegelati_full_float/gegelati_full_float.h"
#include "gegelati_full_pruned/gegelati_full_pruned.h"
#endif

namespace {
using namespace tpgx;
namespace fs = std::filesystem;

using DecideDouble = int (*)(int, const double*);
using DecideFloat = int (*)(int, const float*);

// One agent as the bench sees it: its interpreter form, its generated functions, its inputs.
struct Case {
  std::string name;
  tpg::Agent agent, pruned;
  std::vector<std::uint32_t> roots;  // root indices to decide from
  ObservationTable observations;
  DecideDouble generated = nullptr, generated_pruned = nullptr;
  DecideFloat generated_float = nullptr;
};

#if TPGX_BENCH_GEGELATI_FULL  // only the full graph's case reads the fixtures
fs::path fixtures() {
  if (const char* env = std::getenv("TPGX_GEGELATI_FIXTURES")) return env;
  return TPGX_DEFAULT_FIXTURES;
}
#endif

std::vector<std::uint32_t> every_root(const tpg::Agent& a, bool teams_only) {
  std::vector<std::uint32_t> roots;
  for (std::uint32_t r = 0; r < a.roots.size(); ++r)
    if (!teams_only || a.roots[r].is_team()) roots.push_back(r);
  return roots;
}

Case bundled(const std::string& name, DecideDouble plain, DecideDouble pruned, DecideFloat single) {
  const fs::path examples = fs::path(TPGX_SOURCE_DIR) / "examples";
  Case c;
  c.name = name;
  c.agent = tpg::load_agent(examples / "agents" / (name + ".json"));
  c.roots = {0};
  const forest::ForestConfig config =
      forest::load_forest_config(examples / "envs" / (name + ".json"));
  c.observations = codegen::episode_observations(c.agent, config, {0, 19}, 0);
  c.generated = plain;
  c.generated_pruned = pruned;
  c.generated_float = single;
  return c;
}

std::vector<Case>& cases() {
  static std::vector<Case> all = [] {
    std::vector<Case> v;
#if TPGX_BENCH_GEGELATI_FULL
    if (fs::exists(fixtures() / "gegelati_full.dot")) {
      for (bool teams_only : {false, true}) {
        Case c;
        c.name = teams_only ? "gegelati_full_root_teams" : "gegelati_full";
        c.agent = tpg::import_gegelati_dot(fixtures() / "gegelati_full.dot");
        c.roots = every_root(c.agent, teams_only);
        c.observations = read_observation_csv(fixtures() / "observations.csv", 72);
        c.generated = gegelati_full_decide_root;
        c.generated_pruned = gegelati_full_pruned_decide_root;
        c.generated_float = gegelati_full_float_decide_root;
        v.push_back(std::move(c));
      }
    }
#endif
    v.push_back(bundled("static50", static50_decide_root, static50_pruned_decide_root,
                        static50_float_decide_root));
    v.push_back(bundled("static100", static100_decide_root, static100_pruned_decide_root,
                        static100_float_decide_root));
    v.push_back(bundled("dynamic", dynamic_decide_root, dynamic_pruned_decide_root,
                        dynamic_float_decide_root));
    for (Case& c : v)
      c.pruned = codegen::prepare_agent(c.agent, every_root(c.agent, false), true).agent;
    return v;
  }();
  return all;
}

// `checksum`: the sum of the actions of one pass (the same for both forms of one agent).
void report(benchmark::State& state, std::size_t per_pass, std::int64_t checksum) {
  state.counters["decisions_per_second"] =
      benchmark::Counter(static_cast<double>(per_pass) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["checksum"] = static_cast<double>(checksum / state.iterations());
}

// The libm calls the generated code makes in one pass, with their arguments: the programs it
// runs (bids that depend on the observation, in teams whose edges lead to more than one
// vertex, each once per decision), line by line as it computes them (lines whose operands are
// all known at generation are folded away and call nothing).
struct LibmCalls {
  std::vector<std::vector<double>> args = std::vector<std::vector<double>>(tpg::kOpcodeCount);
  std::size_t decisions = 0, calls = 0;
};

void collect_program_calls(const tpg::Agent& a, const tpg::Program& program, const double* obs,
                           LibmCalls& out) {
  const std::vector<tpg::Opcode> ops = tpg::instruction_opcodes(a);
  const tpg::ProgramAnalysis analysis = tpg::analyse_program(a, program);
  std::vector<double> value(static_cast<std::size_t>(a.nb_registers), 0.0);
  std::vector<char> known(value.size(), 1);
  for (std::size_t l = 0; l < program.lines.size(); ++l) {
    if (!analysis.effective[l]) continue;
    const tpg::Line& line = program.lines[l];
    const tpg::Opcode op = ops[line.instruction];
    double x[2] = {0, 0};
    bool all_known = true;
    for (int k = 0; k < tpg::opcode_arity(op); ++k) {
      const tpg::Operand& o = line.operands[k];
      if (o.source == tpg::kRegisters) {
        x[k] = value[o.location % a.nb_registers];
        all_known = all_known && known[o.location % a.nb_registers];
      } else if (o.source == tpg::kConstants) {
        x[k] = program.constants[o.location % a.nb_constants];
      } else {
        x[k] = obs[o.location % a.observation_size];
        all_known = false;
      }
    }
    if (tpg::opcode_arity(op) < 2) x[1] = x[0];
    if (!all_known && codegen::is_libm_call(op)) {
      out.args[static_cast<std::size_t>(op)].push_back(x[0]);
      ++out.calls;
    }
    value[line.destination] = tpg::apply_opcode(op, x[0], x[1]);
    known[line.destination] = all_known;
  }
}

LibmCalls libm_calls(const Case& c) {
  const tpg::Agent& a = c.agent;
  const tpg::CompiledAgent compiled = tpg::compile_agent(a);
  tpg::DecisionState state(compiled);
  struct Visited : tpg::NullObserver {
    std::vector<std::uint32_t> teams;
    void on_team(std::uint32_t t) { teams.push_back(t); }
  };
  LibmCalls out;
  for (std::uint32_t r : c.roots)
    for (std::size_t i = 0; i < c.observations.rows(); ++i) {
      Visited v;
      tpg::decide(compiled, state, a.roots[r], c.observations.row(i), v);
      std::set<std::uint32_t> run;
      for (std::uint32_t t : v.teams) {
        std::set<std::pair<int, std::uint32_t>> destinations;
        for (const tpg::Edge& e : a.teams[t].edges)
          destinations.insert({e.destination.kind, e.destination.index});
        if (destinations.size() > 1)
          for (const tpg::Edge& e : a.teams[t].edges) run.insert(e.program);
      }
      for (std::uint32_t p : run)
        collect_program_calls(a, a.programs[p], c.observations.row(i), out);
      ++out.decisions;
    }
  return out;
}

// The floor under any bit-exact form of the agent: only its libm calls, grouped by function so
// that nothing but direct calls remains; decisions_per_second_bound = decisions / their time.
void libm_floor(benchmark::State& state, const Case& c) {
  const LibmCalls calls = libm_calls(c);
  for (auto _ : state) bench::call_libm_grouped(calls.args);
  state.counters["libm_calls_per_decision"] =
      static_cast<double>(calls.calls) / static_cast<double>(calls.decisions);
  state.counters["decisions_per_second_bound"] = benchmark::Counter(
      static_cast<double>(calls.decisions) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

void interpreter(benchmark::State& state, const Case& c, bool pruned) {
  const tpg::Agent& agent = pruned ? c.pruned : c.agent;
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  tpg::DecisionState s(compiled);
  std::int64_t checksum = 0;
  for (auto _ : state)
    for (std::uint32_t r : c.roots)
      for (std::size_t i = 0; i < c.observations.rows(); ++i) {
        const int action =
            tpg::decide(compiled, s, agent.roots[r], c.observations.row(i)).action_id;
        benchmark::DoNotOptimize(action);
        checksum += action;
      }
  report(state, c.roots.size() * c.observations.rows(), checksum);
}

void generated(benchmark::State& state, const Case& c, bool pruned) {
  const DecideDouble decide = pruned ? c.generated_pruned : c.generated;
  std::int64_t checksum = 0;
  for (auto _ : state)
    for (std::uint32_t r : c.roots)
      for (std::size_t i = 0; i < c.observations.rows(); ++i) {
        const int action = decide(static_cast<int>(r), c.observations.row(i));
        benchmark::DoNotOptimize(action);
        checksum += action;
      }
  report(state, c.roots.size() * c.observations.rows(), checksum);
}

void float_disagreement(benchmark::State& state, const Case& c) {
  const tpg::CompiledAgent compiled = tpg::compile_agent(c.agent);
  tpg::DecisionState s(compiled);
  std::vector<float> x(c.observations.width);
  std::uint64_t decisions = 0, different = 0;
  for (auto _ : state) {
    decisions = different = 0;
    for (std::uint32_t r : c.roots)
      for (std::size_t i = 0; i < c.observations.rows(); ++i) {
        for (std::size_t j = 0; j < x.size(); ++j)
          x[j] = static_cast<float>(c.observations.row(i)[j]);
        const int single = c.generated_float(static_cast<int>(r), x.data());
        const int engine =
            tpg::decide(compiled, s, c.agent.roots[r], c.observations.row(i)).action_id;
        ++decisions;
        different += single != engine;
      }
  }
  state.counters["decisions"] = static_cast<double>(decisions);
  state.counters["float_disagreements"] = static_cast<double>(different);
  state.counters["float_disagreement_rate"] =
      static_cast<double>(different) / static_cast<double>(decisions);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  for (const Case& c : cases()) {
    for (bool pruned : {false, true}) {
      const std::string suffix = c.name + (pruned ? "_pruned" : "");
      benchmark::RegisterBenchmark(("BM_Interpreter/" + suffix).c_str(), [&c, pruned](
                                                                             benchmark::State& s) {
        interpreter(s, c, pruned);
      })->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_Generated/" + suffix).c_str(), [&c, pruned](
                                                                           benchmark::State& s) {
        generated(s, c, pruned);
      })->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark(("BM_LibmFloor/" + c.name).c_str(), [&c](benchmark::State& s) {
      libm_floor(s, c);
    })->Unit(benchmark::kMillisecond);
    if (c.name != "gegelati_full_root_teams")
      benchmark::RegisterBenchmark(("BM_FloatDisagreement/" + c.name).c_str(),
                                   [&c](benchmark::State& s) { float_disagreement(s, c); })
          ->Iterations(1);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
