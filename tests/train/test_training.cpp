// Training: deterministic at any thread count, improves on a tiny configuration, resumes from a
// checkpoint to the same agent (also after SIGKILL of a real process), and eval is repeatable.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <set>
#include <thread>

#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/train/forest_task.hpp"
#include "core/train/root_selection.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "tests/common/study_params.hpp"

namespace tpgx {
namespace {

namespace fs = std::filesystem;

tpg::TrainParams tiny_params() {
  tpg::TrainParams p = testing::small_study_params(40, 2, 300, 200);
  p.archivingProbability = 0.05;
  return p;
}

tpg::TrainerSetup tiny_setup(int threads, std::uint64_t seed = 3) {
  const forest::ForestConfig env =
      forest::load_forest_config(std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json");
  tpg::TrainerSetup s;
  s.params = tiny_params();
  s.make_environment = train::forest_environment_factory(env);
  s.run_seed = seed;
  s.threads = threads;
  s.environment_description = forest::forest_config_to_json(env);
  return s;
}

std::string train_text(int threads, int generations) {
  tpg::Trainer t(tiny_setup(threads));
  for (int g = 0; g < generations; ++g) t.run_generation();
  return tpg::agent_file_text(t.best_agent());
}

TEST(Training, SameSeedSameAgentAtOneAndTwoThreads) {
  EXPECT_EQ(train_text(1, 6), train_text(2, 6));
}

// A run of make_setup(2) saved at generation 3 in dir/ck.cbor, and a run of make_setup(1)
// resumed from that checkpoint.
template <class MakeSetup>
std::unique_ptr<tpg::Trainer> resumed_from_generation_3(MakeSetup make_setup, const fs::path& dir) {
  fs::create_directories(dir);
  {
    tpg::Trainer t(make_setup(2));
    for (int g = 0; g < 3; ++g) t.run_generation();
    t.save_checkpoint(dir / "ck.cbor");
  }
  auto resumed = std::make_unique<tpg::Trainer>(make_setup(1));
  resumed->load_checkpoint(dir / "ck.cbor");
  return resumed;
}

// Runs `make_setup`'s training for 6 generations at 2 threads, checks 1 thread and a resume from
// generation 3 (saved at 2 threads, continued at 1) give the same agent file, and returns it.
template <class MakeSetup>
std::string deterministic_and_resumable(MakeSetup make_setup, const std::string& name) {
  const auto text = [&](int threads) {
    tpg::Trainer t(make_setup(threads));
    for (int g = 0; g < 6; ++g) t.run_generation();
    return tpg::agent_file_text(t.best_agent());
  };
  const std::string two_threads = text(2);
  EXPECT_EQ(text(1), two_threads) << name;
  const fs::path dir = fs::temp_directory_path() / ("tpgx_" + name + std::to_string(::getpid()));
  const auto resumed = resumed_from_generation_3(make_setup, dir);
  for (int g = 3; g < 6; ++g) resumed->run_generation();
  EXPECT_EQ(tpg::agent_file_text(resumed->best_agent()), two_threads) << name;
  // A checkpoint of the default rules' run is refused (its parameters differ).
  tpg::Trainer other(tiny_setup(1));
  EXPECT_THROW(other.load_checkpoint(dir / "ck.cbor"), ConfigError) << name;
  fs::remove_all(dir);
  return two_threads;
}

// The same determinism and resume guarantees with GEGELATI's rules (evolution "gegelati-1.4"),
// whose populations also keep records of action vertices and may keep an action as best root.
tpg::TrainerSetup gegelati_setup(int threads) {
  tpg::TrainerSetup s = tiny_setup(threads);
  s.params.evolution = tpg::EvolutionMode::kGegelati14;
  return s;
}

TEST(Training, GegelatiRulesSameAgentAtOneAndTwoThreadsAndAfterResume) {
  const std::string agent = deterministic_and_resumable(gegelati_setup, "gegelati_");
  EXPECT_NE(agent, train_text(2, 6)) << "the rule sets evolve different agents";
  EXPECT_NE(agent.find("gegelati-1.4"), std::string::npos) << "recorded in provenance";
  tpg::Trainer t(gegelati_setup(1));
  for (int g = 0; g < 3; ++g) t.run_generation();
  EXPECT_EQ(t.population().action_records.size(), 40u);
}

// fitnessSharing's shares live in the checkpoint (`fitness_shares`), so a resumed run ranks as
// the uninterrupted one.
TEST(Training, FitnessSharingSameAgentAtOneAndTwoThreadsAndAfterResume) {
  const auto sharing_setup = [](int threads) {
    tpg::TrainerSetup s = tiny_setup(threads);
    s.params.fitnessSharing = true;
    return s;
  };
  const std::string agent = deterministic_and_resumable(sharing_setup, "sharing_");
  EXPECT_NE(agent, train_text(2, 6)) << "sharing ranks the roots otherwise";
  EXPECT_NE(agent.find("\"fitnessSharing\": true"), std::string::npos) << "recorded in provenance";
}

// Cubed shares (fitnessSharingExponent 3) rank otherwise again, as deterministically.
TEST(Training, CubedSharesSameAgentAtOneAndTwoThreadsAndAfterResume) {
  const auto setup = [](int threads, double exponent) {
    tpg::TrainerSetup s = tiny_setup(threads);
    s.params.fitnessSharing = true;
    s.params.fitnessSharingExponent = exponent;
    return s;
  };
  const std::string cubed =
      deterministic_and_resumable([&](int threads) { return setup(threads, 3.0); }, "cubed_");
  tpg::Trainer plain(setup(2, 1.0));
  for (int g = 0; g < 6; ++g) plain.run_generation();
  EXPECT_NE(cubed, tpg::agent_file_text(plain.best_agent())) << "cubing changes the ranking";
  EXPECT_NE(cubed.find("\"fitnessSharingExponent\": 3.0"), std::string::npos)
      << "recorded in provenance";
}

TEST(Training, BestScoreImprovesOnATinyConfiguration) {
  tpg::Trainer t(tiny_setup(2));
  const double first = t.run_generation().best_score;
  double last = first;
  for (int g = 1; g < 15; ++g) last = t.run_generation().best_ever;
  EXPECT_GT(last, first);
}

TEST(Training, TrainingSeedsNeverFallInTheEvaluationRange) {
  for (int g = 0; g < 300; ++g)
    for (int i = 0; i < 10; ++i) EXPECT_GE(tpg::training_seed(1, g, i), 1ULL << 63);
  EXPECT_NE(tpg::training_seed(1, 2, 3), tpg::training_seed(1, 3, 2));
  EXPECT_NE(tpg::training_seed(1, 4, 4), tpg::training_seed(2, 4, 4));
}

TEST(Training, CheckpointResumeGivesTheSameAgent) {
  const fs::path dir = fs::temp_directory_path() / ("tpgx_resume_" + std::to_string(::getpid()));
  const auto resumed =
      resumed_from_generation_3([](int threads) { return tiny_setup(threads); }, dir);
  EXPECT_EQ(resumed->generation(), 3);
  for (int g = 3; g < 6; ++g) resumed->run_generation();
  EXPECT_EQ(tpg::agent_file_text(resumed->best_agent()), train_text(2, 6));
  // A checkpoint of another run seed is refused.
  tpg::Trainer other(tiny_setup(1, 99));
  EXPECT_THROW(other.load_checkpoint(dir / "ck.cbor"), ConfigError);
  fs::remove_all(dir);
}

// Curriculum: a run on static100 starts from a static50 run's population, forgets its scores,
// records where it came from, and is as deterministic and resumable as any run.
tpg::TrainerSetup tiny_setup_on(const std::string& env_name, std::uint64_t seed) {
  tpg::TrainerSetup s = tiny_setup(1, seed);
  const forest::ForestConfig env = forest::load_forest_config(
      std::string(TPGX_SOURCE_DIR) + "/examples/envs/" + env_name + ".json");
  s.make_environment = train::forest_environment_factory(env);
  s.environment_description = forest::forest_config_to_json(env);
  return s;
}

TEST(Training, CurriculumStartsFromAnotherRunsPopulation) {
  const fs::path dir =
      fs::temp_directory_path() / ("tpgx_curriculum_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    tpg::Trainer t(tiny_setup(2));
    for (int g = 0; g < 3; ++g) t.run_generation();
    t.save_checkpoint(dir / "static50.cbor");
  }
  auto curriculum_run = [&](int threads, int generations) {
    tpg::TrainerSetup setup = tiny_setup_on("static100", 5);
    setup.threads = threads;
    auto t = std::make_unique<tpg::Trainer>(setup);
    t->start_from_population(dir / "static50.cbor");
    for (int g = 0; g < generations; ++g) t->run_generation();
    return t;
  };
  auto started = curriculum_run(1, 0);
  for (const tpg::TeamRecord& rec : started->population().teams) EXPECT_EQ(rec.evaluations, 0);
  EXPECT_GT(started->population().graph.teams.size(), 0u);

  auto a = curriculum_run(1, 3);
  const tpg::Agent agent = a->best_agent();
  ASSERT_TRUE(agent.provenance.contains("initial_population"));
  EXPECT_EQ(agent.provenance["initial_population"]["run_seed"], 3);
  EXPECT_EQ(agent.provenance["initial_population"]["generations"], 3);
  EXPECT_EQ(tpg::agent_file_text(agent), tpg::agent_file_text(curriculum_run(2, 3)->best_agent()));

  // Resuming the curriculum run's own checkpoint ends with the same agent.
  auto part = curriculum_run(1, 1);
  part->save_checkpoint(dir / "static100.cbor");
  tpg::Trainer resumed(tiny_setup_on("static100", 5));
  resumed.load_checkpoint(dir / "static100.cbor");
  for (int g = 1; g < 3; ++g) resumed.run_generation();
  EXPECT_EQ(tpg::agent_file_text(resumed.best_agent()), tpg::agent_file_text(agent));

  // Other parameters are refused, naming the field; so is a start after the first generation.
  tpg::TrainerSetup other = tiny_setup_on("static100", 5);
  other.params.tpg.nbRoots = 41;
  tpg::Trainer mismatched(other);
  try {
    mismatched.start_from_population(dir / "static50.cbor");
    ADD_FAILURE() << "other parameters accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'params'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(a->start_from_population(dir / "static50.cbor"), ConfigError);
  fs::remove_all(dir);
}

// Island-model merge: several runs' populations become one, every team and program kept with
// its edges renumbered, each run recorded; as deterministic as any run.
TEST(Training, MergedPopulationsKeepEveryTeamAndRecordEachOrigin) {
  const fs::path dir = fs::temp_directory_path() / ("tpgx_merge_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<tpg::Population> sources;
  for (std::uint64_t seed : {3, 4}) {
    tpg::Trainer t(tiny_setup(2, seed));
    for (int g = 0; g < 2; ++g) t.run_generation();
    t.save_checkpoint(dir / ("s" + std::to_string(seed) + ".cbor"));
    sources.push_back(t.population());
  }
  const std::vector<fs::path> both = {dir / "s3.cbor", dir / "s4.cbor"};
  auto merged_run = [&](int threads, int generations) {
    tpg::TrainerSetup setup = tiny_setup_on("dynamic", 6);
    setup.threads = threads;
    auto t = std::make_unique<tpg::Trainer>(setup);
    t->start_from_populations(both);
    for (int g = 0; g < generations; ++g) t->run_generation();
    return t;
  };
  auto start = merged_run(1, 0);
  const tpg::Population& pop = start->population();
  ASSERT_EQ(pop.graph.teams.size(), sources[0].graph.teams.size() + sources[1].graph.teams.size());
  EXPECT_EQ(pop.graph.programs.size(),
            sources[0].graph.programs.size() + sources[1].graph.programs.size());
  EXPECT_EQ(pop.root_teams().size(),
            sources[0].root_teams().size() + sources[1].root_teams().size());
  // The second run's teams follow the first's, unchanged apart from their indices.
  const std::size_t offset = sources[0].graph.teams.size();
  const tpg::Agent second = tpg::extract_policy(
      sources[1].graph, {tpg::VertexRef::kTeam, sources[1].root_teams().front()});
  const tpg::Agent appended = tpg::extract_policy(
      pop.graph, {tpg::VertexRef::kTeam,
                  static_cast<std::uint32_t>(offset + sources[1].root_teams().front())});
  EXPECT_TRUE(appended.same_graph(second));
  std::set<std::uint64_t> uids;
  for (const tpg::TeamRecord& rec : pop.teams) {
    EXPECT_EQ(rec.evaluations, 0);
    uids.insert(rec.uid);
  }
  EXPECT_EQ(uids.size(), pop.teams.size());

  auto a = merged_run(1, 2);
  const tpg::Agent agent = a->best_agent();
  ASSERT_TRUE(agent.provenance["initial_population"].is_array());
  EXPECT_EQ(agent.provenance["initial_population"][1]["run_seed"], 4);
  EXPECT_EQ(tpg::agent_file_text(agent), tpg::agent_file_text(merged_run(2, 2)->best_agent()));

  // Populations of another shape are refused, naming the file.
  tpg::Population odd = sources[1];
  odd.graph.nb_registers += 1;
  EXPECT_THROW(tpg::Population(sources[0]).append(odd), ConfigError);
  tpg::Trainer twice(tiny_setup(1));
  twice.run_generation();
  EXPECT_THROW(twice.start_from_populations(both), ConfigError);
  fs::remove_all(dir);
}

// doValidation: the kept root is the best of the run on fixed validation forests, copied when
// chosen; deterministic at any thread count and across a checkpoint.
tpg::TrainerSetup validating_setup(int threads) {
  tpg::TrainerSetup s = tiny_setup(threads);
  s.params.doValidation = true;
  s.params.nbValidationEpisodes = 6;
  s.params.nbValidatedRootsPerGeneration = 4;
  return s;
}

TEST(Training, ValidationKeepsTheBestRootOnTheValidationForests) {
  const tpg::TrainerSetup setup = validating_setup(2);
  tpg::Trainer t(setup);
  double kept = -1e300;
  for (int g = 0; g < 6; ++g) {
    const tpg::GenerationReport r = t.run_generation();
    EXPECT_GT(r.validated, 0);
    EXPECT_LE(r.validated, 4);
    EXPECT_GE(r.best_ever, kept);  // the best validation score seen never goes down
    kept = r.best_ever;
  }
  const tpg::Agent agent = t.best_agent();
  ASSERT_TRUE(agent.provenance.contains("validation"));
  EXPECT_EQ(agent.provenance["validation"]["episodes"], 6);
  // The saved policy, run again on the validation forests, scores what the trainer says.
  const forest::ForestConfig env =
      forest::load_forest_config(std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json");
  forest::ForestEnv forest_env(env);
  const train::Policy policy = train::agent_policy(agent)();
  double sum = 0;
  for (int e = 0; e < 6; ++e) {
    const std::uint64_t seed = tpg::validation_seed(setup.run_seed, e);
    EXPECT_GE(seed, 1ULL << 63);
    for (int g = 0; g < 6; ++g)
      for (int i = 0; i < 2; ++i) EXPECT_NE(seed, tpg::training_seed(setup.run_seed, g, i));
    // Validation episodes end at maxNbActionsPerEval (300 here), as training episodes do.
    forest_env.reset(seed);
    for (int step = 0; step < setup.params.maxNbActionsPerEval; ++step)
      if (forest_env.step(policy(forest_env.observation())) != forest::Outcome::Running) break;
    sum += forest_env.tpg_score();
  }
  EXPECT_DOUBLE_EQ(sum / 6, t.best_score());
  EXPECT_DOUBLE_EQ(agent.provenance["validation"]["score"].get<double>(), t.best_score());

  // Same agent at one thread, and after a checkpoint and resume.
  const fs::path dir =
      fs::temp_directory_path() / ("tpgx_validation_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    tpg::Trainer first(validating_setup(1));
    for (int g = 0; g < 3; ++g) first.run_generation();
    first.save_checkpoint(dir / "ck.cbor");
  }
  tpg::Trainer resumed(validating_setup(1));
  resumed.load_checkpoint(dir / "ck.cbor");
  tpg::Trainer resumed_at_3(validating_setup(1));
  resumed_at_3.load_checkpoint(dir / "ck.cbor");
  for (int g = 3; g < 6; ++g) resumed.run_generation();
  EXPECT_EQ(tpg::agent_file_text(resumed.best_agent()), tpg::agent_file_text(agent));
  // A checkpoint without validation is not one with it, but its population can start a
  // validating run (validation never changes how a population evolves).
  tpg::Trainer plain(tiny_setup(1));
  EXPECT_THROW(plain.load_checkpoint(dir / "ck.cbor"), ConfigError);
  for (int g = 0; g < 3; ++g) plain.run_generation();
  EXPECT_EQ(plain.population().to_json(), resumed_at_3.population().to_json());
  plain.save_checkpoint(dir / "plain.cbor");
  tpg::Trainer curriculum(validating_setup(1));
  curriculum.start_from_population(dir / "plain.cbor");
  EXPECT_GT(curriculum.run_generation().validated, 0);
  fs::remove_all(dir);
}

// Runs the real CLI; returns its exit status.
int run_cli(const std::vector<std::string>& args, bool wait_for_it, pid_t* pid_out = nullptr) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string cli = TPGX_CLI_PATH;
    argv.push_back(cli.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::freopen("/dev/null", "w", stderr);
    ::freopen("/dev/null", "w", stdout);
    ::execv(cli.c_str(), argv.data());
    ::_exit(127);
  }
  if (pid_out) *pid_out = pid;
  if (!wait_for_it) return 0;
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// `train --init-population` end to end: the CLI starts a static100 run from a static50 run's
// checkpoint and says so in the agent; a checkpoint written with other parameters is refused
// with exit status 2 and no agent file.
TEST(Training, CliCurriculumStartsFromAnotherRunsCheckpoint) {
  const fs::path dir = fs::temp_directory_path() / ("tpgx_cli_curr_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  tpg::TrainParams p = tiny_params();
  p.nbGenerations = 2;
  write_file_atomic(dir / "params.json", tpg::train_params_to_json(p).dump());
  p.tpg.nbRoots = 30;
  write_file_atomic(dir / "other.json", tpg::train_params_to_json(p).dump());
  const std::string envs = std::string(TPGX_SOURCE_DIR) + "/examples/envs/";
  ASSERT_EQ(run_cli({"train", "--env", envs + "static50.json", "--params",
                     (dir / "params.json").string(), "--seed", "4", "--checkpoint",
                     (dir / "ck50").string(), "-o", (dir / "a50.json").string()},
                    true),
            0);
  const std::string from = (dir / "ck50" / "checkpoint.cbor").string();
  ASSERT_EQ(run_cli({"train", "--env", envs + "static100.json", "--params",
                     (dir / "params.json").string(), "--seed", "6", "--init-population", from, "-o",
                     (dir / "a100.json").string()},
                    true),
            0);
  const tpg::Agent agent = tpg::load_agent(dir / "a100.json");
  ASSERT_TRUE(agent.provenance.contains("initial_population"));
  EXPECT_EQ(agent.provenance["initial_population"]["run_seed"], 4);
  EXPECT_EQ(
      run_cli({"train", "--env", envs + "static100.json", "--params", (dir / "other.json").string(),
               "--seed", "6", "--init-population", from, "-o", (dir / "bad.json").string()},
              true),
      2);
  EXPECT_FALSE(fs::exists(dir / "bad.json"));
  // Two checkpoints after one --init-population are merged, with validation switched on.
  p.tpg.nbRoots = 40;
  p.doValidation = true;
  p.nbValidationEpisodes = 3;
  write_file_atomic(dir / "validating.json", tpg::train_params_to_json(p).dump());
  ASSERT_EQ(run_cli({"train", "--env", envs + "dynamic.json", "--params",
                     (dir / "validating.json").string(), "--seed", "7", "--init-population", from,
                     from, "-o", (dir / "merged.json").string()},
                    true),
            0);
  const tpg::Agent merged = tpg::load_agent(dir / "merged.json");
  ASSERT_EQ(merged.provenance["initial_population"].size(), 2u);
  EXPECT_EQ(merged.provenance["validation"]["episodes"], 3);
  fs::remove_all(dir);
}

// Choosing on held-out forests: every root of a checkpoint evaluated on the same forests, the
// ranking in order, the saved policy the first one's; the CLI writes it with its provenance.
TEST(Training, SelectRootRanksEveryRootOnTheSelectionForests) {
  const fs::path dir = fs::temp_directory_path() / ("tpgx_select_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    tpg::Trainer t(tiny_setup(2));
    for (int g = 0; g < 3; ++g) t.run_generation();
    t.save_checkpoint(dir / "ck.cbor");
  }
  const tpg::CheckpointContents ck = tpg::read_checkpoint_contents(dir / "ck.cbor");
  EXPECT_EQ(ck.header.at("generation"), 3);
  EXPECT_FALSE(ck.header.contains("population"));
  const forest::ForestConfig env =
      forest::load_forest_config(std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json");
  const train::RootSelection sel = train::select_root(ck.population, env, 5000, 5009, 2);
  ASSERT_GE(sel.ranking.size(), 2u);
  for (std::size_t i = 1; i < sel.ranking.size(); ++i) {
    const auto& a = sel.ranking[i - 1];
    const auto& b = sel.ranking[i];
    EXPECT_TRUE(a.accuracy > b.accuracy ||
                (a.accuracy == b.accuracy && a.mean_final_y >= b.mean_final_y));
  }
  EXPECT_TRUE(sel.best.same_graph(
      tpg::extract_policy(ck.population.graph, {tpg::VertexRef::kTeam, sel.ranking.front().team})));
  // Each figure is that root's own evaluation on the forests.
  for (std::size_t i : {std::size_t{0}, sel.ranking.size() - 1}) {
    const tpg::Agent policy =
        tpg::extract_policy(ck.population.graph, {tpg::VertexRef::kTeam, sel.ranking[i].team});
    const train::EvalSummary s = train::evaluate(env, 5000, 5009, train::agent_policy(policy), 1);
    EXPECT_DOUBLE_EQ(s.accuracy, sel.ranking[i].accuracy);
    EXPECT_DOUBLE_EQ(s.mean_final_y, sel.ranking[i].mean_final_y);
  }

  const std::string envs = std::string(TPGX_SOURCE_DIR) + "/examples/envs/";
  ASSERT_EQ(run_cli({"select", (dir / "ck.cbor").string(), "--env", envs + "static50.json",
                     "--seeds", "5000..5009", "-o", (dir / "chosen.json").string()},
                    true),
            0);
  const tpg::Agent chosen = tpg::load_agent(dir / "chosen.json");
  EXPECT_TRUE(chosen.same_graph(sel.best));
  EXPECT_EQ(chosen.provenance["run_seed"], 3);
  EXPECT_EQ(chosen.provenance["selection"]["seeds"], nlohmann::json({5000, 5009}));
  EXPECT_DOUBLE_EQ(chosen.provenance["selection"]["accuracy"].get<double>(),
                   sel.ranking.front().accuracy);
  // Not a checkpoint: exit 2, nothing written.
  EXPECT_EQ(run_cli({"select", envs + "static50.json", "--env", envs + "static50.json", "-o",
                     (dir / "bad.json").string()},
                    true),
            2);
  EXPECT_FALSE(fs::exists(dir / "bad.json"));
  fs::remove_all(dir);
}

TEST(Training, KilledProcessResumesToTheSameAgent) {
  const fs::path dir = fs::temp_directory_path() / ("tpgx_kill_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A params file of the tiny configuration, 12 generations.
  tpg::TrainParams p = tiny_params();
  p.nbGenerations = 12;
  write_file_atomic(dir / "params.json", tpg::train_params_to_json(p).dump());
  const std::string env = std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json";
  const std::vector<std::string> base = {
      "train",  "--env", env,         "--params", (dir / "params.json").string(),
      "--seed", "5",     "--threads", "2"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_EQ(run_cli(with({"-o", (dir / "straight.json").string()}), true), 0);

  // Kill -9 a run once its checkpoint exists, at a few different moments, then resume.
  const fs::path ck = dir / "ck";
  for (int round = 0; round < 3; ++round) {
    pid_t pid = 0;
    run_cli(with({"-o", (dir / "resumed.json").string(), "--checkpoint", ck.string(), "--resume"}),
            false, &pid);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(ck / "checkpoint.cbor") && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(40 + 70 * round));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
  }
  ASSERT_EQ(run_cli(with({"-o", (dir / "resumed.json").string(), "--checkpoint", ck.string(),
                          "--resume"}),
                    true),
            0);
  EXPECT_EQ(read_file(dir / "straight.json"), read_file(dir / "resumed.json"));
  // No temporary file is left behind in the checkpoint folder.
  for (const auto& entry : fs::directory_iterator(ck))
    EXPECT_EQ(entry.path().filename(), "checkpoint.cbor");
  fs::remove_all(dir);
}

TEST(Evaluation, SameNumbersTwice) {
  tpg::Trainer t(tiny_setup(2));
  for (int g = 0; g < 3; ++g) t.run_generation();
  const tpg::Agent agent = t.best_agent();
  const forest::ForestConfig env =
      forest::load_forest_config(std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json");
  const auto a = train::evaluate(env, 0, 19, train::agent_policy(agent), 1);
  const auto b = train::evaluate(env, 0, 19, train::agent_policy(agent), 2);
  EXPECT_EQ(train::eval_summary_to_json(a), train::eval_summary_to_json(b));
  EXPECT_EQ(a.goals + a.collisions + a.truncations, 20);
}

}  // namespace
}  // namespace tpgx
