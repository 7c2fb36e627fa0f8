// Hostile inputs at every loader (issue 23): each case must end in a tpgx::ConfigError that names
// the file and the field (the CLI's exit status 2), never a crash, a hang or a silent accept.
// One table per input kind; every row is a damaged copy of a valid input, so a row fails when
// its check is missing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/forest/config.hpp"
#include "core/ppo/trainer.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/params.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/train/forest_task.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "explain/trace_json.hpp"
#include "tests/common/cli.hpp"

namespace tpgx {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::ScratchDir;

const std::string kSource = TPGX_SOURCE_DIR;

// A row: a name, a change to a valid document, and what the error must mention (besides the file).
template <typename Doc>
struct Row {
  const char* name;
  std::function<void(Doc&)> damage;
  const char* mentions;
};

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

void write_cbor(const fs::path& path, const json& doc) {
  const std::vector<std::uint8_t> bytes = json::to_cbor(doc);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

json read_cbor(const fs::path& path) { return json::from_cbor(read_file(path)); }

// `load` must throw a ConfigError naming `file` and containing `mentions`.
void expect_refused(const std::string& row, const fs::path& file, const char* mentions,
                    const std::function<void()>& load) {
  SCOPED_TRACE(row);
  try {
    load();
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(mentions), std::string::npos) << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a ConfigError: " << e.what();
  }
}

// Every row: a damaged copy of `valid` written to `file` (as `write` does), then `load(file)`
// must be refused.
template <typename Doc>
void expect_rows_refused(const std::vector<Row<Doc>>& rows, const Doc& valid, const fs::path& file,
                         const std::function<void(const fs::path&, const Doc&)>& write,
                         const std::function<void(const fs::path&)>& load) {
  for (const Row<Doc>& row : rows) {
    Doc doc = valid;
    row.damage(doc);
    write(file, doc);
    expect_refused(row.name, file, row.mentions, [&] { load(file); });
  }
}

const std::function<void(const fs::path&, const json&)> as_json_text =
    [](const fs::path& path, const json& doc) { write_text(path, doc.dump()); };
const std::function<void(const fs::path&, const json&)> as_cbor = write_cbor;

// --- parameters and environment configs -------------------------------------------------------

TEST(BadInputs, TrainParamsThatWouldNeverFinishAMutationAreRefused) {
  const ScratchDir dir("bad_params");
  const json valid = load_json_file(kSource + "/examples/params/study_best.json");
  const auto only = [](std::vector<const char*> nonzero) {
    return [nonzero](json& j) {
      json& prog = j["mutation"]["prog"];
      for (const char* key : {"pDelete", "pAdd", "pMutate", "pSwap", "pConstantMutation"})
        prog[key] = 0.0;
      for (const char* key : nonzero) prog[key] = 0.5;
    };
  };
  const std::vector<Row<json>> rows = {
      {"pProgramMutation 0", [](json& j) { j["mutation"]["tpg"]["pProgramMutation"] = 0.0; },
       "mutation.tpg.pProgramMutation"},
      {"every program mutation 0", only({}), "mutation.prog"},
      {"maxProgramSize 1, only pDelete",
       [&](json& j) { only({"pDelete"})(j), j["mutation"]["prog"]["maxProgramSize"] = 1; },
       "mutation.prog"},
      {"maxProgramSize 1, only pAdd",
       [&](json& j) { only({"pAdd"})(j), j["mutation"]["prog"]["maxProgramSize"] = 1; },
       "mutation.prog"},
      {"maxProgramSize 1, only pSwap",
       [&](json& j) { only({"pSwap"})(j), j["mutation"]["prog"]["maxProgramSize"] = 1; },
       "mutation.prog"},
      {"only pDelete (a one-line program stays stuck)", only({"pDelete"}), "mutation.prog"},
      {"only pConstantMutation without constants",
       [&](json& j) { only({"pConstantMutation"})(j), j["nbProgramConstant"] = 0; },
       "mutation.prog"},
      {"2^64 - 1 registers", [](json& j) { j["nbRegisters"] = UINT64_MAX; },
       "18446744073709551615"},
  };
  expect_rows_refused<json>(rows, valid, dir / "params.json", as_json_text,
                            [](const fs::path& f) { (void)tpg::load_train_params(f); });
  // Still accepted: a program mutation that always changes something.
  json fine = valid;
  only({"pAdd", "pDelete"})(fine);
  EXPECT_NO_THROW((void)tpg::train_params_from_json(fine, "fine.json"));
}

TEST(BadInputs, EnvConfigsOfHoursOfWorkOrOverflowingNumbersAreRefused) {
  const ScratchDir dir("bad_env");
  const json valid = load_json_file(kSource + "/examples/envs/static50.json");
  const std::vector<Row<json>> rows = {
      {"a million trees, a million tries",
       [](json& j) { j["n_trees"] = 1'000'000, j["max_spawn_attempts"] = 1'000'000; },
       "max_spawn_attempts"},
      {"2^64 - 1 trees", [](json& j) { j["n_trees"] = UINT64_MAX; }, "18446744073709551615"},
  };
  expect_rows_refused<json>(rows, valid, dir / "env.json", as_json_text,
                            [](const fs::path& f) { (void)forest::load_forest_config(f); });
}

TEST(BadInputs, AgentNumbersThatDoNotFitAreReportedAsWritten) {
  const ScratchDir dir("bad_agent");
  const json valid = load_json_file(kSource + "/examples/agents/static50.json");
  const std::vector<Row<json>> rows = {
      {"2^64 - 1 registers", [](json& j) { j["nb_registers"] = UINT64_MAX; },
       "18446744073709551615"},
      {"2^63 constants", [](json& j) { j["nb_constants"] = 1ULL << 63; }, "9223372036854775808"},
      // Wrong types name the value's full path.
      {"a label that is a number", [](json& j) { j["actions"][0]["label"] = 5; },
       "field 'actions[0].label': expected a string"},
      {"a constant that is a string", [](json& j) { j["programs"][0]["constants"][2] = "1"; },
       "field 'programs[0].constants[2]': expected a number"},
      {"an instruction name that is a number", [](json& j) { j["instruction_set"][1] = 3; },
       "field 'instruction_set[1]': expected a string"},
      {"an edge's program that is a string",
       [](json& j) { j["teams"][0]["edges"][0]["program"] = "0"; },
       "field 'teams[0].edges[0].program': expected an integer"},
  };
  expect_rows_refused<json>(rows, valid, dir / "agent.json", as_json_text,
                            [](const fs::path& f) { (void)tpg::load_agent(f); });
}

TEST(BadInputs, DeeplyNestedJsonIsRefusedOnLoad) {
  const ScratchDir dir("bad_nesting");
  const fs::path file = dir / "agent.json";
  json agent = load_json_file(kSource + "/examples/agents/static50.json");
  agent["provenance"] = "DEEP";
  std::string text = agent.dump();
  text.replace(text.find("\"DEEP\""), 6, std::string(100'000, '[') + std::string(100'000, ']'));
  write_text(file, text);
  expect_refused("provenance 100000 levels deep", file, "nested deeper",
                 [&] { (void)tpg::load_agent(file); });
  // The bound leaves room for every file of ours.
  EXPECT_NO_THROW((void)parse_json_text(std::string(200, '[') + std::string(200, ']'), "ok"));
}

// --- checkpoints ------------------------------------------------------------------------------

tpg::TrainerSetup tiny_tpg_setup() {
  const forest::ForestConfig env =
      forest::load_forest_config(kSource + "/examples/envs/static50.json");
  tpg::TrainerSetup s;
  s.params = tpg::load_train_params(kSource + "/examples/params/study_best_validation.json");
  s.params.tpg.nbRoots = 12;
  s.params.nbIterationsPerPolicyEvaluation = 1;
  s.params.maxNbActionsPerEval = 40;
  s.params.nbValidationEpisodes = 1;
  s.params.archiveSize = 50;
  s.params.archivingProbability = 0.5;
  s.make_environment = train::forest_environment_factory(env);
  s.run_seed = 5;
  s.threads = 1;
  s.environment_description = forest::forest_config_to_json(env);
  return s;
}

TEST(BadInputs, DamagedTpgCheckpointsAreRefused) {
  const ScratchDir dir("bad_tpg_checkpoint");
  const fs::path good = dir / "good.cbor";
  {
    tpg::Trainer t(tiny_tpg_setup());
    t.run_generation();
    t.run_generation();
    t.save_checkpoint(good);
  }
  const json valid = read_cbor(good);
  ASSERT_FALSE(valid["archive"]["records"].empty()) << "the rows below need archive records";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Row<json>> rows = {
      {"archive observation -1", [](json& j) { j["archive"]["records"][0][0] = -1; },
       "archive.records[0]"},
      {"archive observation 99999", [](json& j) { j["archive"]["records"][0][0] = 99999; },
       "archive.records[0]"},
      {"archive record without program", [](json& j) { j["archive"]["records"][0].erase(1); },
       "archive.records[0]"},
      {"archive observation of the wrong length",
       [](json& j) { j["archive"]["observations"][0].push_back(0.5); }, "archive.observations[0]"},
      {"archive capacity -1", [](json& j) { j["archive"]["capacity"] = -1; }, "archive.capacity"},
      {"archive capacity 0", [](json& j) { j["archive"]["capacity"] = 0; }, "archive.capacity"},
      {"archive capacity 2^62", [](json& j) { j["archive"]["capacity"] = 1ULL << 62; },
       "archive.capacity"},
      {"one team record missing", [](json& j) { j["population"]["teams"].erase(0); },
       "population.teams"},
      {"one program uid too many", [](json& j) { j["population"]["program_uids"].push_back(7); },
       "population.program_uids"},
      {"duplicate team uid",
       [](json& j) { j["population"]["teams"][1][0] = j["population"]["teams"][0][0]; },
       "appears twice"},
      {"next_uid 0", [](json& j) { j["population"]["next_uid"] = 0; }, "population.next_uid"},
      {"next_uid negative", [](json& j) { j["population"]["next_uid"] = -3; },
       "population.next_uid"},
      {"NaN score", [&](json& j) { j["population"]["teams"][0][1] = nan; }, "population.teams[0]"},
      {"negative evaluation count", [](json& j) { j["population"]["teams"][0][2] = -1; },
       "population.teams[0]"},
      {"huge evaluation count", [](json& j) { j["population"]["teams"][0][2] = 1LL << 40; },
       "population.teams[0]"},
      {"best_uid missing", [](json& j) { j.erase("best_uid"); }, "best_uid"},
      {"best_uid negative", [](json& j) { j["best_uid"] = -1; }, "best_uid"},
      {"best_score NaN", [&](json& j) { j["best_score"] = nan; }, "best_score"},
      {"generation -1", [](json& j) { j["generation"] = -1; }, "generation"},
      {"generation 2^63", [](json& j) { j["generation"] = 1ULL << 63; }, "generation"},
      {"validation score NaN", [&](json& j) { j["validation"]["best_score"] = nan; },
       "validation.best_score"},
      {"graph damaged", [](json& j) { j["population"]["graph"]["nb_registers"] = UINT64_MAX; },
       "population.graph"},
      // Wrong types name the value's full path, inside the population's graph too.
      {"generation a string", [](json& j) { j["generation"] = "3"; },
       "field 'generation': expected an integer"},
      {"best_score a string", [](json& j) { j["best_score"] = "1"; },
       "field 'best_score': expected a number"},
      {"team uid a string", [](json& j) { j["population"]["teams"][0][0] = "1"; },
       "field 'population.teams[0][0]': expected a non-negative integer"},
      {"graph label a number", [](json& j) { j["population"]["graph"]["actions"][0]["label"] = 1; },
       "field 'population.graph.actions[0].label': expected a string"},
      {"archived observation value a string",
       [](json& j) { j["archive"]["observations"][0][0] = "0.5"; },
       "field 'archive.observations[0][0]': expected a number"},
      {"validation record uid a string",
       [](json& j) { j["validation"]["best_record"]["uid"] = "1"; },
       "field 'validation.best_record.uid': expected a non-negative integer"},
      {"validation score pair of three",
       [](json& j) {
         j["validation"]["scores"] = {{1, 2, 3}};
       },
       "field 'validation.scores[0]'"},
  };
  expect_rows_refused<json>(rows, valid, dir / "damaged.cbor", as_cbor, [](const fs::path& f) {
    tpg::Trainer t(tiny_tpg_setup());
    t.load_checkpoint(f);
  });
  // The undamaged checkpoint still resumes.
  tpg::Trainer t(tiny_tpg_setup());
  EXPECT_NO_THROW(t.load_checkpoint(good));
  // `select` opens a checkpoint without a trainer: the header it reads is checked as well.
  const std::vector<Row<json>> select_rows = {
      {"generation a string", [](json& j) { j["generation"] = "2"; },
       "field 'generation': expected an integer"},
      {"run_seed missing", [](json& j) { j.erase("run_seed"); }, "field 'run_seed': missing"},
      {"team record of two", [](json& j) { j["population"]["teams"][0].erase(2); },
       "field 'population.teams[0]'"},
  };
  expect_rows_refused<json>(select_rows, valid, dir / "damaged.cbor", as_cbor,
                            [](const fs::path& f) { (void)tpg::read_checkpoint_contents(f); });
  EXPECT_NO_THROW((void)tpg::read_checkpoint_contents(good));
}

// fitnessSharing's `fitness_shares`: [uid, sum of shares, generations] per living root.
TEST(BadInputs, DamagedFitnessSharesAreRefused) {
  const ScratchDir dir("bad_tpg_shares");
  const fs::path good = dir / "good.cbor";
  const auto sharing_setup = [] {
    tpg::TrainerSetup s = tiny_tpg_setup();
    s.params.fitnessSharing = true;
    return s;
  };
  {
    tpg::Trainer t(sharing_setup());
    t.run_generation();
    t.run_generation();
    t.save_checkpoint(good);
  }
  const json valid = read_cbor(good);
  ASSERT_GE(valid["fitness_shares"].size(), 2u) << "the rows below need two shares";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Row<json>> rows = {
      {"shares missing", [](json& j) { j.erase("fitness_shares"); }, "field 'fitness_shares'"},
      {"share of two", [](json& j) { j["fitness_shares"][0].erase(2); }, "fitness_shares[0]"},
      {"negative sum", [](json& j) { j["fitness_shares"][0][1] = -0.5; }, "fitness_shares[0][1]"},
      {"NaN sum", [&](json& j) { j["fitness_shares"][0][1] = nan; }, "fitness_shares[0][1]"},
      {"no generation", [](json& j) { j["fitness_shares"][0][2] = 0; }, "fitness_shares[0][2]"},
      {"uid twice", [](json& j) { j["fitness_shares"][1][0] = j["fitness_shares"][0][0]; },
       "appears twice"},
  };
  expect_rows_refused<json>(rows, valid, dir / "damaged.cbor", as_cbor, [&](const fs::path& f) {
    tpg::Trainer t(sharing_setup());
    t.load_checkpoint(f);
  });
  tpg::Trainer t(sharing_setup());
  EXPECT_NO_THROW(t.load_checkpoint(good));
}

TEST(BadInputs, DeeplyNestedCheckpointIsRefusedOnLoad) {
  const ScratchDir dir("deep_checkpoint");
  const fs::path file = dir / "deep.cbor";
  std::string bytes(200'000, '\x81');  // an array of one element, 200000 times
  bytes += '\xf6';                     // null
  write_text(file, bytes);
  expect_refused("train --resume", file, "nested deeper", [&] {
    tpg::Trainer t(tiny_tpg_setup());
    t.load_checkpoint(file);
  });
  expect_refused("select", file, "nested deeper",
                 [&] { (void)tpg::read_checkpoint_contents(file); });
  expect_refused("ppo --resume", file, "nested deeper", [&] {
    ppo::PpoTrainer t({ppo::PpoConfig{},
                       forest::load_forest_config(kSource + "/examples/envs/static50.json"), 1, 1});
    t.load_checkpoint(file);
  });
}

TEST(BadInputs, DamagedPpoCheckpointsAreRefused) {
  const ScratchDir dir("bad_ppo_checkpoint");
  const fs::path good = dir / "good.cbor";
  ppo::PpoConfig config = ppo::load_ppo_config(kSource + "/fuzz/corpus/ppo_config/tiny_tanh.json");
  const forest::ForestConfig env =
      forest::load_forest_config(kSource + "/examples/envs/static50.json");
  const ppo::TrainerSetup setup{config, env, 3, 1};
  {
    ppo::PpoTrainer t(setup);
    t.save_checkpoint(good);
  }
  const json valid = read_cbor(good);
  const std::vector<Row<json>> rows = {
      {"outcome out of the enum",
       [](json& j) {
         j["recent"] = json::array({{1.0, 10, 7}});
       },
       "recent"},
      {"outcome running",
       [](json& j) {
         j["recent"] = json::array({{1.0, 10, 0}});
       },
       "recent"},
      {"updates -1", [](json& j) { j["updates"] = -1; }, "updates"},
      {"episodes 2^63", [](json& j) { j["episodes"] = 1ULL << 63; }, "episodes"},
      // Wrong types name the value's full path.
      {"seed a string", [](json& j) { j["seed"] = "3"; },
       "field 'seed': expected a non-negative integer"},
      {"a weight that is a string", [](json& j) { j["policy"][4] = "0.5"; },
       "field 'policy[4]': expected a number"},
      {"an environment's episode count a string", [](json& j) { j["envs"][0]["episodes"] = "0"; },
       "field 'envs[0].episodes': expected a non-negative integer"},
      {"a replayed action that is a string",
       [](json& j) { j["envs"][0]["actions"] = json::array({"1"}); },
       "field 'envs[0].actions[0]': expected an integer"},
      {"a recent episode's length a string",
       [](json& j) {
         j["recent"] = json::array({{1.0, "10", 1}});
       },
       "field 'recent[0][1]': expected an integer"},
      {"format missing", [](json& j) { j.erase("format"); }, "field 'format': missing"},
  };
  expect_rows_refused<json>(rows, valid, dir / "damaged.cbor", as_cbor, [&](const fs::path& f) {
    ppo::PpoTrainer t(setup);
    t.load_checkpoint(f);
  });
  ppo::PpoTrainer t(setup);
  EXPECT_NO_THROW(t.load_checkpoint(good));
}

// --- GEGELATI .dot and traces -----------------------------------------------------------------

TEST(BadInputs, DamagedGegelatiDotIsRefusedNamingNodeAndLine) {
  const ScratchDir dir("bad_dot");
  const std::string valid = read_file(kSource + "/fuzz/corpus/gegelati_dot/tiny.dot");
  const auto replace = [](const std::string& from, const std::string& to) {
    return [from, to](std::string& text) {
      const std::size_t at = text.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    };
  };
  const auto append = [](const std::string& lines) {
    return [lines](std::string& text) { text.insert(text.rfind('}'), lines); };
  };
  const std::vector<Row<std::string>> rows = {
      {"four constants", replace("//1|2|3|4|5|", "//1|2|3|4|"), ":6: node P0: 4 constants"},
      {"a constant that is no number", replace("//1|2|3|4|5|", "//1|2|x|4|5|"), ":6: node P0"},
      {"1e999", replace("//1|2|3|4|5|", "//1|2|1e999|4|5|"), "not a finite number"},
      {"empty label", replace("label=\"6|0&2|10#0|0&#92;n\"", "label=\"\""), "node I1"},
      {"P -> P", append("\t\tP0 -> P1\n"), "P0 -> P1"},
      {"unknown node kind", append("\t\tX0 [label=\"?\"]\n"), "node X0"},
      {"cycle between teams",
       append("\t\tT1\n\t\tP2 [shape=point] //1|1|1|1|1|\n\t\tI2 [label=\"1|0&2|3#1|4&#92;n\"]\n"
              "\t\tP2 -> I2\n\t\tT1 -> P2 -> T0\n\t\tP3 [shape=point] //1|1|1|1|1|\n"
              "\t\tI3 [label=\"1|0&2|3#1|4&#92;n\"]\n\t\tP3 -> I3\n\t\tT0 -> P3 -> T1\n"),
       "cycle (T"},
  };
  expect_rows_refused<std::string>(
      rows, valid, dir / "agent.dot",
      [](const fs::path& f, const std::string& t) { write_text(f, t); },
      [](const fs::path& f) { (void)tpg::import_gegelati_dot(f); });
  EXPECT_NO_THROW((void)tpg::import_gegelati_dot_text(valid, "tiny.dot"));
}

TEST(BadInputs, TracesThatDoNotFitAreRefused) {
  const ScratchDir dir("bad_trace");
  const json valid = load_json_file(kSource + "/fuzz/corpus/trace_json/four_steps.json");
  const std::vector<Row<json>> rows = {
      {"agent hash not a hash", [](json& j) { j["agent_hash"] = "not-a-hash"; }, "agent_hash"},
      {"position outside the area", [](json& j) { j["steps"][1]["x"] = 1e5; }, "steps[1].x"},
      {"path not from the root", [](json& j) { j["root_vertex"] = "T1"; }, "team"},
  };
  expect_rows_refused<json>(rows, valid, dir / "trace.json", as_json_text,
                            [](const fs::path& f) { (void)explain::load_trace(f); });
}

}  // namespace
}  // namespace tpgx
