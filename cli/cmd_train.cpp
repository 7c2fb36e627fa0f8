// `train` (TPG evolution with progress, checkpoints and resume) and `eval` (the study's metrics).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/agent_input.hpp"
#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "cli/output_path.hpp"
#include "cli/ppo_commands.hpp"
#include "cli/process_context.hpp"
#include "core/env/env_config.hpp"
#include "core/forest/config.hpp"
#include "core/ppo/model.hpp"
#include "core/ppo/teacher.hpp"
#include "core/ppo/teacher_states.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/train/environment_mirror.hpp"
#include "core/train/forest_task.hpp"
#include "core/train/learning_curve.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/seed_range.hpp"

namespace tpgx::cli {
namespace {

std::atomic<bool> g_stop{false};
std::ostream g_silent(nullptr);  // what processes other than rank 0 print to
// Learning curves evaluate on the study's forests (never used for a choice).
constexpr std::uint64_t kCurveLastSeed = 99;
constexpr const char* kCurveSeeds = "0..99";
// The first SIGINT/SIGTERM stops after the current generation; a second one ends the process at
// once with the signal's own status (the last checkpoint is whole: it is written atomically).
extern "C" void on_interrupt(int sig) {
  if (g_stop.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

struct TrainOptions {
  std::string env, params, output, checkpoint_dir, algo = "tpg", ppo_config, curve, teacher;
  std::optional<double> teacher_weight;  // absent: TeacherSetup's default
  std::optional<int> teacher_states;     // the supervised form (TeacherStatesSetup)
  std::optional<double> teacher_epsilon;
  std::vector<std::string> init_population;  // one checkpoint, or several to merge
  std::uint64_t seed = 0, steps = 0;
  int generations = -1;
  int threads = 0;
  bool resume = false, json = false;
};

std::string format_duration(double s) {
  char buf[32];
  const long t = std::lround(s);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

// The teacher's options only make sense together: refused (exit status 2) otherwise.
void check_teacher_options(const TrainOptions& o) {
  if (o.algo == "ppo" && !o.teacher.empty())
    throw tpgx::ConfigError("--teacher: a teacher shapes TPG training only (--algo tpg)");
  for (const auto& [given, name] : {std::pair{o.teacher_weight.has_value(), "--teacher-weight"},
                                    std::pair{o.teacher_states.has_value(), "--teacher-states"},
                                    std::pair{o.teacher_epsilon.has_value(), "--teacher-epsilon"}})
    if (given && o.teacher.empty())
      throw tpgx::ConfigError(std::string(name) + ": needs --teacher MODEL");
  if (o.teacher_weight && o.teacher_states)
    throw tpgx::ConfigError(
        "--teacher-weight: weighs the teacher in flights; --teacher-states scores the states "
        "alone");
  if (o.teacher_epsilon && !o.teacher_states)
    throw tpgx::ConfigError("--teacher-epsilon: needs --teacher-states N");
  if (o.teacher_weight && !(std::isfinite(*o.teacher_weight) && *o.teacher_weight > 0))
    throw tpgx::ConfigError("--teacher-weight: expected a finite number > 0, found " +
                            std::to_string(*o.teacher_weight));
  if (o.teacher_epsilon && !(*o.teacher_epsilon >= 0 && *o.teacher_epsilon <= 1))
    throw tpgx::ConfigError("--teacher-epsilon: expected a number in [0, 1], found " +
                            std::to_string(*o.teacher_epsilon));
}

// Training against a teacher (docs/training.md, "A teacher"): its score replaces the training
// environment's; validation keeps the environment's own score.
void add_teacher(const TrainOptions& o, const env::EnvConfig& env, tpg::TrainerSetup& setup,
                 std::ostream& log) {
  const std::string origin = "--teacher " + o.teacher;
  const ppo::PpoModel model = ppo::load_model(o.teacher);
  setup.make_validation_environment = setup.make_environment;
  setup.teacher_description = ppo::teacher_description(o.teacher);
  if (!o.teacher_states) {
    const ppo::TeacherSetup teacher{o.teacher_weight.value_or(ppo::TeacherSetup{}.weight)};
    setup.make_environment = ppo::teacher_environment_factory(env, model, teacher, origin);
    setup.teacher_description["weight"] = teacher.weight;
    return;
  }
  ppo::TeacherStatesSetup states_setup;
  states_setup.count = *o.teacher_states;
  states_setup.epsilon = o.teacher_epsilon.value_or(states_setup.epsilon);
  states_setup.seed = o.seed;
  auto states = std::make_shared<const ppo::TeacherStates>(
      ppo::collect_teacher_states(env, model, states_setup, origin));
  log << "teacher: " << states->count() << " states from its flights (epsilon "
      << states_setup.epsilon << ")\n";
  setup.make_environment = ppo::teacher_states_factory(std::move(states), env, states_setup);
  setup.teacher_description["states"] = states_setup.count;
  setup.teacher_description["epsilon"] = states_setup.epsilon;
  setup.teacher_description["states_per_episode"] = states_setup.states_per_episode;
}

int run_train(const TrainOptions& o) {
  refuse_output_over_input(o.output, {o.env, o.params, o.ppo_config, o.curve, o.teacher});
  for (const std::string& start : o.init_population) refuse_output_over_input(o.output, {start});
  check_teacher_options(o);
  if (o.algo == "ppo") {
    if (mpi_session().size() > 1)
      throw AgreedError(
          "--algo ppo trains in one process (at most 2 threads): run it without mpirun");
    PpoTrainRequest r;
    r.env = o.env;
    r.config = o.ppo_config;
    r.output = o.output;
    r.checkpoint_dir = o.checkpoint_dir;
    r.curve = o.curve;
    r.steps = o.steps;
    r.seed = o.seed;
    r.threads = o.threads;
    r.resume = o.resume;
    r.json = o.json;
    return run_ppo_training(r);
  }
  // Under mpirun every process prepares the same run; a failure on any of them (a file missing
  // on one node) ends them all with its message instead of leaving the others waiting.
  const dist::MpiSession& session = mpi_session();
  std::ostream& log = is_lead_process() ? std::cerr : g_silent;
  std::unique_ptr<tpg::Trainer> trainer_owner;
  env::EnvConfig env;
  tpg::TrainParams params;
  tpg::TrainerSetup setup;
  std::filesystem::path checkpoint;
  std::string setup_error;
  try {
    if (o.params.empty()) throw tpgx::ConfigError("--params: required for --algo tpg");
    env = env::load_env_config(o.env);
    params = tpg::load_train_params(o.params);
    if (o.generations >= 0) params.nbGenerations = o.generations;
    if (params.tpg.nbActions != 0 && params.tpg.nbActions != env.nb_actions())
      throw tpgx::ConfigError(
          o.params + ": field 'mutation.tpg.nbActions': " + std::to_string(params.tpg.nbActions) +
          " does not match the environment's " + std::to_string(env.nb_actions()) + " actions");
    if (params.maxNbActionsPerEval > env.max_steps())
      log << "note: maxNbActionsPerEval " << params.maxNbActionsPerEval
          << " > the environment's max_steps " << env.max_steps() << ": episodes end at "
          << env.max_steps() << "\n";
    setup.params = params;
    setup.make_environment = train::environment_factory(env);
    setup.mirror = train::environment_mirror(env);
    if (params.pMirrorEdge > 0 && !setup.mirror)
      throw tpgx::ConfigError(o.params + ": field 'pMirrorEdge': the environment " + o.env +
                              " has no mirror of its inputs and actions (the drone forest has "
                              "one, without lidar_sector_minima)");
    if (!o.teacher.empty()) add_teacher(o, env, setup, log);
    setup.run_seed = o.seed;
    setup.threads = worker_threads(o.threads > 0 ? o.threads : params.nbThreads);
    setup.environment_description = env::env_config_to_json(env);
    setup.distribution = session.distribution();
    trainer_owner = std::make_unique<tpg::Trainer>(setup);
    tpg::Trainer& trainer = *trainer_owner;
    bool resumed = false;
    if (!o.checkpoint_dir.empty()) {
      checkpoint = std::filesystem::path(o.checkpoint_dir) / "checkpoint.cbor";
      if (o.resume && std::filesystem::exists(checkpoint)) {
        trainer.load_checkpoint(checkpoint);
        resumed = true;
        log << "resumed from " << checkpoint.string() << " after generation "
            << trainer.generation() << "\n";
      }
    } else if (o.resume) {
      throw tpgx::ConfigError("--resume: needs --checkpoint DIR");
    }
    // A resumed run's checkpoint already holds the taken-over population (and says so).
    if (!o.init_population.empty() && !resumed) {
      trainer.start_from_populations({o.init_population.begin(), o.init_population.end()});
      log << "starting from the population" << (o.init_population.size() > 1 ? "s" : "") << " of";
      for (const std::string& path : o.init_population) log << " " << path;
      log << "\n";
    }
    if (!o.checkpoint_dir.empty() && is_lead_process())
      std::filesystem::create_directories(o.checkpoint_dir);
  } catch (const std::exception& e) {
    setup_error = e.what();
    if (setup_error.empty()) setup_error = "setup failed";
  }
  if (const std::string agreed = session.agree(setup_error); !agreed.empty()) {
    if (session.size() > 1) throw AgreedError(agreed);
    throw tpgx::ConfigError(agreed);
  }
  tpg::Trainer& trainer = *trainer_owner;
  if (session.size() > 1)
    log << "training over " << session.size() << " processes x " << setup.threads << " threads\n";

  // The learning curve: the kept root on the study's forests after every generation (evaluated
  // again only when the kept policy changed: the same policy gives the same figures).
  train::LearningCurve curve;
  const bool with_curve = !o.curve.empty() && is_lead_process();
  if (with_curve) {
    curve = train::resume_learning_curve(o.curve, "tpg", kCurveSeeds, trainer.generation());
    if (trainer.generation() > 0 &&
        (curve.points.empty() || curve.points.back().iteration != trainer.generation()))
      log << "note: " << o.curve << " has no point for generation " << trainer.generation()
          << ": its environment steps restart from the last point it has\n";
  }
  std::optional<tpg::Agent> curve_policy;
  train::EvalSummary curve_eval;

  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const bool tty = ::isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  const int first = trainer.generation();
  const double wall_before = curve.points.empty() ? 0 : curve.points.back().wall_seconds;
  // A stop request may reach the processes of an MPI job at different moments: they agree before
  // every generation, so all stop after the same one.
  while (trainer.generation() < params.nbGenerations && !(g_stop = session.any(g_stop))) {
    const tpg::GenerationReport r = trainer.run_generation();
    if (!checkpoint.empty() && is_lead_process()) trainer.save_checkpoint(checkpoint);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (with_curve) {
      tpg::Agent kept = trainer.best_agent();
      if (!curve_policy || !curve_policy->same_graph(kept)) {
        curve_eval =
            train::evaluate(env, 0, kCurveLastSeed, train::agent_policy(kept), setup.threads);
        curve_policy = std::move(kept);
      }
      const std::uint64_t steps_before = curve.points.empty() ? 0 : curve.points.back().env_steps;
      curve.points.push_back({trainer.generation(), steps_before + r.env_steps,
                              wall_before + elapsed, curve_eval.accuracy, curve_eval.mean_final_y});
      train::write_learning_curve(o.curve, curve);
    }
    const int done_here = trainer.generation() - first;
    const double remaining = elapsed / done_here * (params.nbGenerations - trainer.generation());
    const double steps_per_s = r.seconds > 0 ? static_cast<double>(r.env_steps) / r.seconds : 0;
    char line[256];
    std::snprintf(
        line, sizeof line,
        "gen %d/%d  best %.3f  mean %.3f  min %.3f  kept %.3f  %.0f steps/s  elapsed %s  left %s",
        r.generation + 1, params.nbGenerations, r.best_score, r.mean_score, r.min_score,
        r.best_ever, steps_per_s, format_duration(elapsed).c_str(),
        format_duration(remaining).c_str());
    if (tty)
      log << "\r\033[K" << line << std::flush;
    else
      log << line << "\n";
    if (o.json && is_lead_process()) {
      nlohmann::json j = {{"generation", r.generation}, {"best", r.best_score},
                          {"mean", r.mean_score},       {"min", r.min_score},
                          {"kept_best", r.best_ever},   {"env_steps", r.env_steps},
                          {"seconds", r.seconds},       {"steps_per_second", steps_per_s},
                          {"roots", r.nb_roots},        {"teams", r.nb_teams},
                          {"programs", r.nb_programs},  {"threads", setup.threads},
                          {"elapsed", elapsed}};
      if (params.doValidation) j["validated"] = r.validated;
      if (params.actionProfileNiches) j["niche_elites"] = r.niche_elites;
      if (params.evolution == tpg::EvolutionMode::kGegelati14)
        j["uniqueness_give_ups"] = r.uniqueness_give_ups;
      if (session.size() > 1) {
        j["processes"] = session.size();
        j["exchanged_bytes"] = r.exchanged_bytes;
        j["exchange_seconds"] = r.exchange_seconds;
      }
      std::cout << j.dump() << std::endl;
    }
  }
  if (tty) log << "\n";
  if (g_stop) {
    log << "interrupted after generation " << trainer.generation()
        << (checkpoint.empty() ? " (no --checkpoint: nothing saved)\n"
                               : "; resume with --checkpoint " + o.checkpoint_dir + " --resume\n");
    return 130;
  }
  if (trainer.generation() == 0)
    throw tpgx::ConfigError(
        "--generations / nbGenerations: 0 generations train nothing, so there is no agent to "
        "write");
  const tpg::Agent agent = trainer.best_agent();
  if (is_lead_process()) tpg::save_agent(agent, o.output);
  log << "wrote " << o.output << (params.doValidation ? ": validation score " : ": score ")
      << trainer.best_score() << ", " << agent.teams.size() << " teams, " << agent.programs.size()
      << " programs\n";
  return kOk;
}

struct EvalOptions {
  std::string agent, env, seeds = "0..99", episodes_csv;
  int root = 0, threads = 0;
  bool json = false;
  forest::LidarNoise noise;  // --lidar-noise, --dropout, --noise-seed
};

int run_eval(const EvalOptions& o) {
  const env::EnvConfig env = env::load_env_config(o.env);
  const SeedRange seeds = parse_seed_range(o.seeds, "--seeds");
  const int threads = worker_threads(o.threads);
  forest::validate_lidar_noise(o.noise);
  const train::EvalSummary s = train::evaluate(
      env, seeds.first, seeds.last, policy_argument(o.agent, env, o.env, o.root), threads, o.noise);
  if (!o.episodes_csv.empty()) {
    std::ostringstream csv;
    csv << "seed,outcome,final_y,steps,tpg_score\n";
    for (const auto& e : s.episodes)
      csv << e.seed << "," << forest::outcome_name(e.outcome) << "," << e.final_y << "," << e.steps
          << "," << e.tpg_score << "\n";
    write_file_atomic(o.episodes_csv, csv.str());
  }
  if (o.json) {
    nlohmann::json j = train::eval_summary_to_json(s);
    j["agent"] = o.agent;
    j["env"] = o.env;
    j["seeds"] = {seeds.first, seeds.last};
    // Only when the scans were perturbed: a plain evaluation's document is the one every other
    // producer of it writes (the Python module's evaluate).
    if (o.noise.sigma > 0 || o.noise.dropout > 0)
      j["lidar_noise"] = {
          {"sigma", o.noise.sigma}, {"dropout", o.noise.dropout}, {"seed", o.noise.seed}};
    std::cout << j.dump(1) << "\n";
    return kOk;
  }
  std::printf("episodes: %zu (seeds %llu..%llu)\n", s.episodes.size(),
              static_cast<unsigned long long>(seeds.first),
              static_cast<unsigned long long>(seeds.last));
  if (o.noise.active())
    std::printf("lidar noise: sigma %g m, dropout %g, noise seed %llu\n", o.noise.sigma,
                o.noise.dropout, static_cast<unsigned long long>(o.noise.seed));
  std::printf("goals: %d collisions: %d truncations: %d\n", s.goals, s.collisions, s.truncations);
  std::printf("accuracy: %.1f%% distance: %.2f m\n", 100.0 * s.accuracy, s.mean_final_y);
  return kOk;
}

void register_train_commands(CLI::App& app, Registry& registry) {
  auto t = std::make_shared<TrainOptions>();
  CLI::App* train =
      registry.add(app, "train", "Train an agent on a drone forest", [t] { return run_train(*t); });
  train->add_option("--algo", t->algo, "tpg (default) or ppo")
      ->check(CLI::IsMember({"tpg", "ppo"}));
  train
      ->add_option("--config", t->ppo_config,
                   "PPO config JSON (--algo ppo; default: SB3's defaults)")
      ->check(CLI::ExistingFile);
  train->add_option("--steps", t->steps, "environment steps to train (--algo ppo)")
      ->check(integer_in(1));
  train->add_option("--env", t->env, "environment config JSON")
      ->required()
      ->check(CLI::ExistingFile);
  train->add_option("--params", t->params, "GEGELATI params.json (--algo tpg)")
      ->check(CLI::ExistingFile);
  train->add_option("--seed", t->seed, "run seed")->check(integer_in(0))->required();
  train->add_option("-o,--output", t->output, "agent file to write")->required();
  train->add_option("--generations", t->generations, "override nbGenerations")
      ->check(integer_in(1, 2147483647));
  train
      ->add_option("--threads", t->threads,
                   "worker threads (default: params nbThreads, else all cores)")
      ->check(thread_count());
  train->add_option("--checkpoint", t->checkpoint_dir, "folder for the per-generation checkpoint");
  train->add_flag("--resume", t->resume, "continue from the checkpoint in --checkpoint");
  train
      ->add_option(
          "--init-population", t->init_population,
          "curriculum: start from the population of another run's checkpoint.cbor (any environment "
          "or seed, same params), every score forgotten; several checkpoints are merged into one "
          "population")
      ->check(CLI::ExistingFile);
  train
      ->add_option("--teacher", t->teacher,
                   "--algo tpg: a PPO model whose policy shapes the training score (distillation "
                   "in the agent's flights, or with --teacher-states on the teacher's states; "
                   "docs/training.md, \"A teacher\")")
      ->check(CLI::ExistingFile);
  train->add_option("--teacher-weight", t->teacher_weight,
                    "points taken off for disagreeing with the teacher on every step (default 50; "
                    "the goal is worth 100)");
  train
      ->add_option("--teacher-states", t->teacher_states,
                   "distil on N states of the teacher's own flights instead of in flights: a "
                   "root's training score is 100 x (1 - its mean disagreement there)")
      ->check(CLI::Range(1, 10'000'000));
  train->add_option("--teacher-epsilon", t->teacher_epsilon,
                    "with --teacher-states: probability of a random action in the teacher's "
                    "flights (default 0.3)");
  train->add_flag("--json", t->json, "one JSON object per generation on stdout");
  train->add_option("--curve", t->curve,
                    "learning curve CSV: evaluation accuracy against environment steps, rewritten "
                    "after every evaluation (tpg: the kept root on seeds 0..99 after every "
                    "generation; ppo: the config's eval_every and eval_episodes)");

  auto e = std::make_shared<EvalOptions>();
  CLI::App* eval = registry.add(app, "eval", "The study's metrics of an agent over a seed range",
                                [e] { return run_eval(*e); });
  eval->add_option("AGENT", e->agent, "TPG agent JSON, GEGELATI .dot file or PPO model JSON")
      ->required()
      ->check(CLI::ExistingFile);
  eval->add_option("--env", e->env, "environment config JSON")
      ->required()
      ->check(CLI::ExistingFile);
  eval->add_option("--seeds", e->seeds, "forest seeds A..B (default 0..99)");
  eval->add_option("--root", e->root, "root index (default 0)")->check(integer_in(0, 2147483647));
  eval->add_option("--threads", e->threads, "threads (default: all cores)")->check(thread_count());
  eval->add_option("--episodes-csv", e->episodes_csv, "write one line per episode");
  eval->add_flag("--json", e->json, "JSON output");
  eval->add_option("--lidar-noise", e->noise.sigma,
                   "Gaussian noise (standard deviation, m) on every beam's distance, clipped to "
                   "[0, range]; deterministic per seed (default 0)");
  eval->add_option("--dropout", e->noise.dropout,
                   "probability that a beam reads nothing in range, per beam and step (default 0)");
  eval->add_option("--noise-seed", e->noise.seed, "seed of the noise streams (default 0)");
}

const CommandRegistrar kTrainCommands(30, register_train_commands);

}  // namespace
}  // namespace tpgx::cli
