// TPG engine speed: decisions per second on GEGELATI's trained full graph over its fixture
// observations, effective lines per second on 96-line programs, and one study-sized generation.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "bench/libm_calls.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/evolution/program_mutation.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/tpg/program_analysis.hpp"
#include "core/train/forest_task.hpp"
#include "core/util/csv.hpp"

namespace {
using namespace tpgx;

std::filesystem::path fixtures() {
  if (const char* env = std::getenv("TPGX_GEGELATI_FIXTURES")) return env;
  return std::filesystem::path(TPGX_SOURCE_DIR) / ".." / "shared" / "fixtures" / "gegelati";
}

void BM_DecideGegelatiFull(benchmark::State& state) {
  const auto dir = fixtures();
  if (!std::filesystem::exists(dir / "gegelati_full.dot")) {
    state.SkipWithError("GEGELATI fixtures not found (set TPGX_GEGELATI_FIXTURES)");
    return;
  }
  const tpg::Agent agent = tpg::import_gegelati_dot(dir / "gegelati_full.dot");
  const ObservationTable obs = read_observation_csv(dir / "observations.csv", 72);
  const tpg::CompiledAgent c = tpg::compile_agent(agent);
  tpg::DecisionState s(c);
  std::vector<tpg::VertexRef> roots;
  for (auto r : agent.roots)
    if (r.is_team()) roots.push_back(r);
  std::int64_t decisions = 0;
  for (auto _ : state) {
    for (auto r : roots)
      for (std::size_t i = 0; i < obs.rows(); ++i)
        benchmark::DoNotOptimize(tpg::decide(c, s, r, obs.row(i)).action_id);
    decisions += static_cast<std::int64_t>(roots.size() * obs.rows());
  }
  state.counters["decisions_per_second"] =
      benchmark::Counter(static_cast<double>(decisions), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DecideGegelatiFull)->Unit(benchmark::kMillisecond);

// Programs of 96 lines that are all effective: each line writes r0 from r0 (and, for binary
// instructions, an observation or a constant), with the study's instruction mix (values may
// become non-finite along the chain, as in evolved programs) (`transcendental` false keeps only + -
// * / max relu, to show the interpreter's own cost apart from libm's).
tpg::Agent chain_agent(bool transcendental) {
  tpg::Agent a;
  a.actions = {{0, "a"}};
  Rng rng(7);
  const int arith[] = {0, 1, 2, 3, 4, 10};
  for (int p = 0; p < 16; ++p) {
    tpg::Program prog;
    prog.constants = {0.5, 1.5, -2.0, 3.0, 0.25};
    for (int l = 0; l < 96; ++l) {
      tpg::Line line;
      line.instruction = transcendental ? static_cast<std::uint8_t>(rng.below(11))
                                        : static_cast<std::uint8_t>(arith[rng.below(6)]);
      line.destination = 0;
      line.operands[0] = {tpg::kRegisters, 0};
      line.operands[1] = {
          static_cast<std::uint8_t>(rng.below(2) ? tpg::kObservation : tpg::kConstants),
          static_cast<std::uint16_t>(rng.below(72))};
      prog.lines.push_back(line);
    }
    a.programs.push_back(prog);
  }
  return a;
}

void effective_lines(benchmark::State& state, bool transcendental) {
  const tpg::Agent a = chain_agent(transcendental);
  const tpg::CompiledAgent c = tpg::compile_agent(a);
  std::int64_t lines = 0;
  for (const auto& p : c.programs) lines += p.line_count;
  std::vector<double> memory = tpg::make_memory(c);
  std::vector<double> observation(c.observation_size);
  Rng rng(3);
  for (double& v : observation) v = rng.uniform01();
  std::int64_t executed = 0;
  for (auto _ : state) {
    for (const auto& p : c.programs)
      benchmark::DoNotOptimize(tpg::run_program(c, p, memory.data(), observation.data()));
    executed += lines;
  }
  state.counters["effective_lines_per_second"] =
      benchmark::Counter(static_cast<double>(executed), benchmark::Counter::kIsRate);
}
void BM_EffectiveLines96StudyMix(benchmark::State& s) { effective_lines(s, true); }
void BM_EffectiveLines96Arithmetic(benchmark::State& s) { effective_lines(s, false); }
BENCHMARK(BM_EffectiveLines96StudyMix);
BENCHMARK(BM_EffectiveLines96Arithmetic);

// The floor under the study mix: only the libm calls (exp, log, cos, sin, tan) of the same
// chains, on the operand values the chains give them, grouped by function so that nothing but
// direct calls remains (no dispatch, no dependency chain). Bit-exact GEGELATI results need
// glibc's own functions, so no interpreter of these programs can beat lines / (this time); the
// counter reports that bound.
void BM_EffectiveLines96StudyMixLibmOnly(benchmark::State& state) {
  const tpg::Agent a = chain_agent(true);
  std::vector<double> observation(static_cast<std::size_t>(a.observation_size));
  Rng rng(3);
  for (double& v : observation) v = rng.uniform01();
  // Replay the chains line by line (each line reads r0 and writes r0) to collect the inputs.
  const std::vector<tpg::Opcode> ops = tpg::instruction_opcodes(a);
  std::vector<std::vector<double>> inputs(tpg::kOpcodeCount);
  std::int64_t lines = 0;
  for (const tpg::Program& p : a.programs) {
    double r0 = 0.0;
    for (const tpg::Line& l : p.lines) {
      const tpg::Operand& o = l.operands[1];
      const double b = o.source == tpg::kObservation ? observation[o.location % observation.size()]
                                                     : p.constants[o.location % p.constants.size()];
      const tpg::Opcode op = ops[l.instruction];
      inputs[static_cast<std::size_t>(op)].push_back(r0);
      r0 = tpg::apply_opcode(op, r0, b);
      ++lines;
    }
  }
  std::int64_t executed = 0;
  for (auto _ : state) {
    bench::call_libm_grouped(inputs);
    executed += lines;
  }
  std::size_t calls = 0;
  for (tpg::Opcode op :
       {tpg::Opcode::exp, tpg::Opcode::ln, tpg::Opcode::cos, tpg::Opcode::sin, tpg::Opcode::tan})
    calls += inputs[static_cast<std::size_t>(op)].size();
  state.counters["libm_calls_per_pass"] = static_cast<double>(calls);
  state.counters["effective_lines_per_second_bound"] =
      benchmark::Counter(static_cast<double>(executed), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EffectiveLines96StudyMixLibmOnly);

// Generations of the study's setting on static50 with 2 threads (the first ones: episodes are
// short while agents still crash early; `tpg-explain bench train` measures later generations).
void BM_StudyGenerationsStatic50(benchmark::State& state) {
  const auto env =
      forest::load_forest_config(std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json");
  tpg::TrainerSetup setup;
  setup.params =
      tpg::load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best.json");
  setup.make_environment = train::forest_environment_factory(env);
  setup.run_seed = 1;
  setup.threads = 2;
  setup.environment_description = forest::forest_config_to_json(env);
  std::uint64_t steps = 0;
  double seconds = 0;
  for (auto _ : state) {
    tpg::Trainer trainer(setup);
    for (int g = 0; g < 10; ++g) {
      const auto r = trainer.run_generation();
      steps += r.env_steps;
      seconds += r.seconds;
    }
  }
  state.counters["env_steps_per_second"] = static_cast<double>(steps) / seconds;
  state.counters["seconds_per_generation"] =
      seconds / (10.0 * static_cast<double>(state.iterations()));
}
BENCHMARK(BM_StudyGenerationsStatic50)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
