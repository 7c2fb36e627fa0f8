#pragma once
// The generation loop (populate, evaluate, remove, keep the best) with N worker threads, and
// optionally over several processes (TrainerSetup::distribution).
// Deterministic: every (generation, root, iteration) evaluation has its own seed and random
// stream derived by hashing, and results are combined in a fixed order, so the same run seed
// gives the same agent at any thread count. A checkpoint after every generation lets a killed
// run resume to the same final agent.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/tpg/evolution/archive.hpp"
#include "core/tpg/evolution/job_distribution.hpp"
#include "core/tpg/evolution/learning_environment.hpp"
#include "core/tpg/evolution/params.hpp"
#include "core/tpg/evolution/population.hpp"
#include "core/util/thread_pool.hpp"

namespace tpgx::tpg {

struct GenerationReport {
  int generation = 0;
  double best_score = 0, mean_score = 0, min_score = 0;  // over this generation's root teams
  double best_ever = 0;  // the kept best root's score (its validation score with doValidation)
  int validated = 0;     // roots run on the validation forests this generation (doValidation)
  int uniqueness_give_ups = 0;  // "gegelati-1.4": new programs accepted without being unique
  int niche_elites = 0;         // actionProfileNiches: roots the removal protected (niche elites)
  std::uint64_t env_steps = 0;  // environment steps this generation
  double seconds = 0;           // wall time of this generation
  int nb_roots = 0, nb_teams = 0, nb_programs = 0;  // roots: "gegelati-1.4" counts actions too
  std::uint64_t exchanged_bytes = 0;  // results shared between processes (0 when alone)
  double exchange_seconds = 0;        // wall time in those exchanges (waiting for others included)
};

struct TrainerSetup {
  TrainParams params;
  EnvironmentFactory make_environment;
  // doValidation's episodes; null: make_environment. A run whose training score is shaped (a
  // teacher, core/ppo/teacher.hpp) validates on the environment's own score.
  EnvironmentFactory make_validation_environment;
  std::uint64_t run_seed = 0;
  int threads = 1;
  nlohmann::json environment_description;  // recorded in checkpoints and the agent's provenance
  // What shapes the training score beyond the environment (a teacher); null: nothing. When set,
  // recorded beside the environment as "teacher", and a checkpoint must match it.
  nlohmann::json teacher_description;
  // Several processes (core/dist); null: this process runs every job. Never changes the run.
  std::shared_ptr<JobDistribution> distribution;
  // The environment's mirror, for params.pMirrorEdge (the trainer refuses the key without one).
  std::optional<EdgeMirror> mirror;
};

// Seed of the forest seen in iteration `iteration` of `generation`: the top bit is set, so it
// never falls in an evaluation range of small seeds (e.g. 0..99).
std::uint64_t training_seed(std::uint64_t run_seed, int generation, int iteration);
// Seed of validation forest `episode` (doValidation): the same in every generation, top bit set,
// from another hash stream than the training seeds.
std::uint64_t validation_seed(std::uint64_t run_seed, int episode);

// A checkpoint opened for inspection, without resuming its run: the population and the header
// fields (format, version, run_seed, params, environment, generation, ...; population and
// archive left out). Throws tpgx::ConfigError naming the file.
struct CheckpointContents {
  Population population;
  nlohmann::json header;
};
CheckpointContents read_checkpoint_contents(const std::filesystem::path& path);

// The provenance of a policy taken from a run (docs/agent-format.md): tool and method, the run's
// identity as a checkpoint header holds it (run_seed, params, environment, generation, and
// initial_population when present) and the root's training record (score, evaluations).
nlohmann::json run_provenance(const nlohmann::json& run, const TeamRecord& root);

// fitnessSharing: the sum of a root's shares (forest_shares) over the generations it was
// evaluated in, and their count; the removal ranks by their ratio.
struct SharedRecord {
  double sum = 0.0;
  int generations = 0;
};

class Trainer {
 public:
  explicit Trainer(TrainerSetup setup);

  // Runs one generation (0-based index generation()). Returns its report.
  GenerationReport run_generation();
  int generation() const { return generation_; }  // generations completed

  // The kept best root's policy, with provenance.
  Agent best_agent() const;
  double best_score() const;  // the kept root's training (or, doValidation, validation) score

  // Checkpoint: the complete state (CBOR), written atomically.
  void save_checkpoint(const std::filesystem::path& path) const;
  // Restores a checkpoint written with the same parameters, environment and run seed
  // (throws tpgx::ConfigError otherwise).
  void load_checkpoint(const std::filesystem::path& path);
  // Curriculum start, before the first generation: takes the population (teams and programs)
  // of another run's checkpoint, possibly trained on another environment or with another run
  // seed, with every score forgotten and an empty archive, so this run re-evaluates it on its
  // own environment. The parameters must match (nbGenerations and the validation settings aside).
  // The origin is recorded in this run's checkpoints and in the agent's provenance.
  void start_from_population(const std::filesystem::path& other_checkpoint);
  // The same from several runs' checkpoints at once (an island-model merge): the first
  // population, then each further one appended (Population::append), all scores forgotten.
  void start_from_populations(const std::vector<std::filesystem::path>& checkpoints);

  const Population& population() const { return population_; }

 private:
  void evaluate(GenerationReport& report);
  void decimate();
  void keep_best_by_training_score();
  // doValidation: runs the best not yet validated roots on the validation forests and keeps the
  // best validation score seen in the whole run.
  void validate(GenerationReport& report);
  Agent with_provenance(Agent agent, const TeamRecord& rec) const;
  // run_seed, params, environment, generation and initial_population (when set): what
  // checkpoints start with and provenance repeats.
  nlohmann::json run_identity() const;

  TrainerSetup setup_;
  std::unique_ptr<ThreadPool> pool_;  // setup_.threads threads for evaluation and validation
  Population population_;
  Archive archive_;
  int generation_ = 0;
  std::uint64_t best_uid_ = 0;
  double best_score_ = -1e300;
  int best_generation_ = -1;
  nlohmann::json initial_population_;  // null, or where start_from_population took it from
  // actionProfileNiches: the roots the removal spares (niche_elites); set by evaluate, used once
  // by decimate.
  std::vector<std::uint32_t> spared_;  // team indices
  // fitnessSharing: per living root's uid, its shares (SharedRecord).
  std::map<std::uint64_t, SharedRecord> shares_;

  // doValidation state. A team never changes after it is made, so its validation score is
  // computed once (kept while the team lives). The kept root's policy is copied when chosen: the
  // root itself may leave the population later.
  std::map<std::uint64_t, double> validation_scores_;  // by team uid
  std::optional<Agent> validated_best_;
  TeamRecord validated_best_record_;  // its training record when it was chosen
  double validated_best_score_ = -1e300;
  int validated_best_generation_ = -1;
};

}  // namespace tpgx::tpg
