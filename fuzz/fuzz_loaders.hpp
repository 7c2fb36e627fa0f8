#pragma once
// What each fuzz target does with one input, shared with the regression test that replays
// fuzz/regressions/ in the normal build (tests/robustness/test_fuzz_regressions.cpp).
// A loader may reject its input only with tpgx::ConfigError. Anything else — another exception,
// a broken round trip (std::logic_error here), a crash, a hang, a sanitizer report — is a bug.
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/env/episode.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/evolution/params.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/train/forest_task.hpp"
#include "core/util/csv.hpp"
#include "core/util/json_config.hpp"
#include "core/util/run_statistics.hpp"
#include "core/util/run_table.hpp"
#if TPGX_FUZZ_HAVE_EXPLAIN
#include "explain/stats_file.hpp"
#include "explain/trace_json.hpp"
#endif
#if TPGX_FUZZ_HAVE_PPO
#include "core/ppo/config.hpp"
#include "core/ppo/model.hpp"
#include "core/ppo/trainer.hpp"
#endif

namespace tpgx::fuzz {

inline void check(bool ok, const char* what) {
  if (!ok) throw std::logic_error(std::string("fuzz property broken: ") + what);
}

// An accepted agent is usable: compile it and take one decision from every root.
inline void decide_from_every_root(const tpg::Agent& agent) {
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  tpg::DecisionState state(compiled);
  const std::vector<double> observation(static_cast<std::size_t>(agent.observation_size), 0.5);
  for (const tpg::VertexRef root : agent.roots) {
    const tpg::Decision d = tpg::decide(compiled, state, root, observation.data());
    check(d.action_vertex < agent.actions.size(), "decision ends on an action vertex");
  }
}

// Agent JSON (docs/agent-format.md): accepted agents save and load back to the same graph.
inline void run_agent_json(const std::string& text) {
  try {
    const tpg::Agent agent = tpg::agent_from_json(parse_json_text(text, "fuzz.json"), "fuzz.json");
    const tpg::Agent again = tpg::agent_from_json(tpg::agent_to_json(agent), "again.json");
    check(again.same_graph(agent), "agent JSON round trip");
    decide_from_every_root(agent);
  } catch (const ConfigError&) {}
}

// The study's params.json (comments allowed): accepted parameters round-trip.
inline void run_train_params(const std::string& text) {
  try {
    const tpg::TrainParams params =
        tpg::train_params_from_json(parse_json_text(text, "params.json"), "params.json");
    const nlohmann::json written = tpg::train_params_to_json(params);
    check(tpg::train_params_to_json(tpg::train_params_from_json(written, "again.json")) == written,
          "params round trip");
  } catch (const ConfigError&) {}
}

// Environment configs of every kind (docs/env-config-format.md, docs/corridor-format.md), read
// as the commands read them: accepted configs round-trip exactly, and an episode of them runs.
inline void run_forest_config(const std::string& text) {
  try {
    const env::EnvConfig config =
        env::env_config_from_json(parse_json_text(text, "env.json"), "env.json");
    check(env::env_config_from_json(env::env_config_to_json(config), "again.json") == config,
          "env config round trip");
    if (config.corridor()) {
      env::CorridorEpisode episode(*config.corridor());
      for (int k = 0; k < 4 && !episode.done(); ++k) episode.step(k % config.nb_actions());
    }
  } catch (const ConfigError&) {}
}

// GEGELATI .dot import (libcgraph inside): an imported agent is valid and usable.
inline void run_gegelati_dot(const std::string& text) {
  try {
    const tpg::Agent agent = tpg::import_gegelati_dot_text(text, "fuzz.dot");
    tpg::validate_agent(agent);
    decide_from_every_root(agent);
  } catch (const ConfigError&) {}
}

// Observation CSV: the first byte picks the expected width (any, 1, 3 or the study's 72).
inline void run_observation_csv(const std::string& input) {
  if (input.empty()) return;
  constexpr std::size_t kWidths[] = {0, 1, 3, 72};
  const std::size_t width = kWidths[static_cast<unsigned char>(input[0]) % 4];
  try {
    const ObservationTable table = parse_observation_csv(input.substr(1), "fuzz.csv", width);
    check(width == 0 || table.values.empty() || table.width == width, "width as asked");
    check(table.width == 0 || table.values.size() % table.width == 0, "whole rows");
  } catch (const ConfigError&) {}
}

// Run tables (docs/run-table-format.md): accepted tables write back to an equal table, and every
// figure column aggregates (seed-stats) without error.
inline void run_run_table(const std::string& text) {
  try {
    const RunTable table = parse_run_table(text, "runs.csv");
    const std::string written = run_table_to_csv(table);
    check(run_table_to_csv(parse_run_table(written, "again.csv")) == written,
          "run table round trip");
    for (std::size_t f = 0; f < table.figure_columns.size() && !table.rows.empty(); ++f) {
      std::vector<double> values;
      for (const RunTable::Row& row : table.rows) values.push_back(row.figures[f]);
      const RunSummary s = summarize_runs(values, {20, 0.95, 0});
      check(s.min <= s.median && s.median <= s.max, "median within the range");
    }
  } catch (const ConfigError&) {}
}

// Checkpoints are read from a path: each input goes to this process's own scratch file.
inline std::filesystem::path scratch_file(const char* name) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("tpgx_fuzz_" + std::to_string(::getpid()) + "_" + name);
  return path;
}
inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The run the TPG checkpoint seeds were written by (fuzz/corpus/tpg_checkpoint/): a checkpoint
// of another run is refused before its population is read, so the fuzzer mutates one of this.
inline tpg::TrainerSetup checkpoint_fuzz_setup() {
  tpg::TrainerSetup s;
  s.params.tpg.nbRoots = 8;
  s.params.nbIterationsPerPolicyEvaluation = 1;
  s.params.maxNbActionsPerEval = 20;
  s.params.archiveSize = 20;
  s.params.archivingProbability = 0.5;
  const forest::ForestConfig env{};
  s.make_environment = train::forest_environment_factory(env);
  s.run_seed = 1;
  s.threads = 1;
  s.environment_description = forest::forest_config_to_json(env);
  return s;
}

// TPG checkpoints (docs/training.md), as --resume and select read them: an accepted checkpoint
// runs one more generation (every archive index and population array is used). Returns whether
// the input was accepted.
inline bool run_tpg_checkpoint(const std::string& bytes) {
  const std::filesystem::path file = scratch_file("tpg.cbor");
  write_bytes(file, bytes);
  bool accepted = false;
  try {
    (void)tpg::read_checkpoint_contents(file);
    tpg::Trainer trainer(checkpoint_fuzz_setup());
    trainer.load_checkpoint(file);
    trainer.run_generation();
    accepted = true;
  } catch (const ConfigError&) {}
  std::filesystem::remove(file);
  return accepted;
}

#if TPGX_FUZZ_HAVE_EXPLAIN
// Trace files (docs/trace-format.md): an accepted trace writes back to text that reads to the
// same trace.
inline void run_trace_json(const std::string& text) {
  try {
    const explain::EpisodeTrace trace =
        explain::trace_from_json(parse_json_text(text, "trace.json"), "trace.json");
    const std::string written = explain::trace_file_text(trace);
    const explain::EpisodeTrace again =
        explain::trace_from_json(parse_json_text(written, "again.json"), "again.json");
    check(explain::trace_file_text(again) == written, "trace round trip");
  } catch (const ConfigError&) {}
}

// Stats documents (docs/trace-format.md, "Stats document"), read back against the bundled
// static50 agent as `dot --stats` does: accepted win counts are shaped like the agent's edges.
inline void run_stats_json(const std::string& text) {
  static const tpg::Agent agent =
      tpg::load_agent(std::string(TPGX_FUZZ_SOURCE_DIR) + "/examples/agents/static50.json");
  try {
    const explain::StatsEdgeWins wins = explain::stats_edge_wins_from_json(
        parse_json_text(text, "stats.json"), "stats.json", agent);
    check(wins.root < agent.roots.size(), "stats root in range");
    check(wins.wins.size() == agent.teams.size(), "stats shaped like the agent's teams");
    for (std::size_t t = 0; t < wins.wins.size(); ++t)
      check(wins.wins[t].size() == agent.teams[t].edges.size(), "stats shaped like the edges");
  } catch (const ConfigError&) {}
}
#endif

#if TPGX_FUZZ_HAVE_PPO
// PPO model files (docs/ppo.md): an accepted model writes back to the same text and its greedy
// policy picks one of the environment's actions.
inline void run_ppo_model(const std::string& text) {
  try {
    const ppo::PpoModel model =
        ppo::model_from_json(parse_json_text(text, "model.json"), "model.json");
    const std::string written = ppo::model_to_json(model).dump();
    const ppo::PpoModel again =
        ppo::model_from_json(parse_json_text(written, "again.json"), "again.json");
    check(ppo::model_to_json(again).dump() == written, "PPO model round trip");
    const std::vector<double> observation(static_cast<std::size_t>(model.env.observation_size()),
                                          0.5);
    const int action = ppo::greedy_policy(model)()(observation.data());
    check(action >= 0 && action < model.env.nb_actions(), "greedy action in range");
  } catch (const ConfigError&) {}
}

// PPO training configs (docs/ppo.md): accepted configs round-trip exactly.
inline void run_ppo_config(const std::string& text) {
  try {
    const ppo::PpoConfig config =
        ppo::ppo_config_from_json(parse_json_text(text, "ppo.json"), "ppo.json");
    const nlohmann::json written = ppo::ppo_config_to_json(config);
    check(ppo::ppo_config_to_json(ppo::ppo_config_from_json(written, "again.json")) == written,
          "PPO config round trip");
  } catch (const ConfigError&) {}
}

// The run the PPO checkpoint seeds were written by (fuzz/corpus/ppo_checkpoint/): a tiny network
// on the default forest.
inline ppo::TrainerSetup ppo_checkpoint_fuzz_setup() {
  ppo::PpoConfig c;
  c.n_steps = 16;
  c.n_envs = 2;
  c.batch_size = 16;
  c.n_epochs = 1;
  c.pi_layers = {4};
  c.vf_layers = {3};
  c.eval_every = 0;
  return {c, forest::ForestConfig{}, 1, 1};
}

// PPO checkpoints (docs/ppo.md): an accepted checkpoint trains one more update. Returns whether
// the input was accepted.
inline bool run_ppo_checkpoint(const std::string& bytes) {
  const std::filesystem::path file = scratch_file("ppo.cbor");
  write_bytes(file, bytes);
  bool accepted = false;
  try {
    ppo::PpoTrainer trainer(ppo_checkpoint_fuzz_setup());
    trainer.load_checkpoint(file);
    trainer.run_update();
    accepted = true;
  } catch (const ConfigError&) {}
  std::filesystem::remove(file);
  return accepted;
}
#endif

}  // namespace tpgx::fuzz
