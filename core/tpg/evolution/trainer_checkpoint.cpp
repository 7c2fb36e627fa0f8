// Trainer's checkpoints: writing, resuming, curriculum and island starts, and opening one for
// inspection (docs/training.md lists the fields).
#include <cmath>
#include <string>
#include <vector>

#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/util/cbor_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"

namespace tpgx::tpg {

namespace {
constexpr const char* kCheckpointFormat = "tpg-explain-checkpoint";
constexpr int kCheckpointVersion = 1;
}  // namespace

namespace {
nlohmann::json team_record_to_json(const TeamRecord& rec) {
  return {{"uid", rec.uid}, {"score_sum", rec.score_sum}, {"evaluations", rec.evaluations}};
}
// Scores are finite, or -1e300 before anything was scored; never NaN.
double read_score(const JsonReader& v) {
  const double x = v.real();
  if (std::isnan(x)) v.fail("expected a number" + v.got());
  return x;
}

int read_int(const JsonReader& v, int min, int max) {
  return static_cast<int>(v.integer(min, max));
}

TeamRecord team_record_from_json(const JsonReader& in) {
  const double sum = read_score(in["score_sum"]);
  return {in["uid"].uint64(), sum, read_int(in["evaluations"], 0, 1 << 30)};
}
}  // namespace

void Trainer::save_checkpoint(const std::filesystem::path& path) const {
  nlohmann::json j = run_identity();
  j.update(nlohmann::json{{"format", kCheckpointFormat},
                          {"version", kCheckpointVersion},
                          {"population", population_.to_json()},
                          {"archive", archive_.to_json()},
                          {"best_uid", best_uid_},
                          {"best_score", best_score_},
                          {"best_generation", best_generation_}});
  if (setup_.params.fitnessSharing) {
    nlohmann::json shares = nlohmann::json::array();
    for (const auto& [uid, rec] : shares_) shares.push_back({uid, rec.sum, rec.generations});
    j["fitness_shares"] = shares;
  }
  if (setup_.params.doValidation) {
    nlohmann::json scores = nlohmann::json::array();
    for (const auto& [uid, score] : validation_scores_) scores.push_back({uid, score});
    j["validation"] = {
        {"scores", scores},
        {"best_score", validated_best_score_},
        {"best_generation", validated_best_generation_},
        {"best_record", team_record_to_json(validated_best_record_)},
        {"best_policy", validated_best_ ? agent_to_json(*validated_best_) : nlohmann::json()}};
  }
  write_cbor_atomic(path, j);
}

namespace {
// The checkpoint's parameters equal `wanted`, nbGenerations aside (a finished run can be continued
// for more generations, and a curriculum stage may run its own number). A curriculum start also
// ignores the validation settings: they choose which root is kept, never how the population
// evolves.
void check_same_params(const JsonReader& in, const TrainParams& wanted_params,
                       bool ignore_validation = false) {
  nlohmann::json saved = in["params"].json(), wanted = train_params_to_json(wanted_params);
  std::vector<const char*> ignored = {"nbGenerations"};
  if (ignore_validation)
    ignored.insert(ignored.end(),
                   {"doValidation", "nbValidationEpisodes", "nbValidatedRootsPerGeneration"});
  for (const char* key : ignored) {
    saved.erase(key);
    wanted.erase(key);
  }
  if (saved != wanted) in["params"].fail("the checkpoint was written with other parameters");
}

nlohmann::json read_checkpoint(const std::string& origin) {
  nlohmann::json j = read_cbor_file(origin, "checkpoint");
  if (!j.is_object() || !j.contains("format") || j["format"] != kCheckpointFormat)
    throw ConfigError(origin + ": field 'format': not a tpg-explain checkpoint");
  if (!j.contains("version") || j["version"] != kCheckpointVersion)
    throw ConfigError(origin + ": field 'version': unsupported checkpoint version");
  return j;
}
}  // namespace

CheckpointContents read_checkpoint_contents(const std::filesystem::path& path) {
  const std::string origin = path.string();
  nlohmann::json j = read_checkpoint(origin);
  const JsonReader in(j, origin);
  // What `select` and run_provenance read from the header must be there.
  for (const char* key : {"run_seed", "params", "environment"}) (void)in[key];
  (void)in["generation"].integer(0, 1 << 30);
  Population population = Population::from_json(in["population"]);
  CheckpointContents c{std::move(population), std::move(j)};
  c.header.erase("population");
  c.header.erase("archive");
  return c;
}

void Trainer::load_checkpoint(const std::filesystem::path& path) {
  const std::string origin = path.string();
  const nlohmann::json j = read_checkpoint(origin);
  const JsonReader in(j, origin);
  if (in["run_seed"].json() != setup_.run_seed)
    in["run_seed"].fail("the checkpoint was written with another --seed");
  check_same_params(in, setup_.params);
  if (in["environment"].json() != setup_.environment_description)
    in["environment"].fail("the checkpoint was written for another environment");
  const nlohmann::json teacher = in.has("teacher") ? j["teacher"] : nlohmann::json();
  if (teacher != setup_.teacher_description)
    throw ConfigError(origin + ": field 'teacher': the checkpoint was written " +
                      (teacher.is_null() ? std::string("without a teacher")
                                         : "with another teacher (" + teacher.dump() + ")"));
  population_ = Population::from_json(in["population"]);
  archive_ = Archive::from_json(in["archive"], static_cast<std::size_t>(setup_.params.archiveSize),
                                population_.graph.observation_size);
  constexpr int kMaxGeneration = 1 << 30;
  generation_ = read_int(in["generation"], 0, kMaxGeneration);
  best_uid_ = in["best_uid"].uint64();
  best_score_ = read_score(in["best_score"]);
  best_generation_ = read_int(in["best_generation"], -1, generation_);
  initial_population_ = in.has("initial_population") ? j["initial_population"] : nlohmann::json();
  shares_.clear();
  if (setup_.params.fitnessSharing) {
    const JsonReader shares = in["fitness_shares"];
    for (std::size_t i = 0, n = shares.array_size(); i < n; ++i) {
      const JsonReader entry = shares.at(i);
      if (entry.array_size() != 3)
        entry.fail("expected [uid, sum of shares, generations]" + entry.got());
      const double sum = read_score(entry.at(1));
      if (sum < 0) entry.at(1).fail("a sum of shares is at least 0" + entry.at(1).got());
      const std::uint64_t uid = entry.at(0).uint64();
      const int generations = read_int(entry.at(2), 1, kMaxGeneration);
      if (!shares_.emplace(uid, SharedRecord{sum, generations}).second)
        entry.at(0).fail("uid appears twice");
    }
  }
  if (setup_.params.doValidation) {
    const JsonReader v = in["validation"];
    validation_scores_.clear();
    const JsonReader scores = v["scores"];
    for (std::size_t i = 0, n = scores.array_size(); i < n; ++i) {
      const JsonReader entry = scores.at(i);
      if (entry.array_size() != 2) entry.fail("expected a [uid, score] pair" + entry.got());
      validation_scores_[entry.at(0).uint64()] = read_score(entry.at(1));
    }
    validated_best_score_ = read_score(v["best_score"]);
    validated_best_generation_ = read_int(v["best_generation"], -1, generation_);
    validated_best_record_ = team_record_from_json(v["best_record"]);
    validated_best_.reset();
    const JsonReader policy = v["best_policy"];
    if (!policy.json().is_null()) validated_best_ = agent_from_json(policy);
  }
}

void Trainer::start_from_population(const std::filesystem::path& other_checkpoint) {
  start_from_populations({other_checkpoint});
}

void Trainer::start_from_populations(const std::vector<std::filesystem::path>& checkpoints) {
  if (generation_ != 0)
    throw ConfigError("a population can only be taken over before the first generation");
  if (checkpoints.empty()) throw ConfigError("no population to start from");
  Population merged;
  nlohmann::json origins = nlohmann::json::array();
  for (std::size_t k = 0; k < checkpoints.size(); ++k) {
    const std::string origin = checkpoints[k].string();
    const nlohmann::json j = read_checkpoint(origin);
    const JsonReader in(j, origin);
    check_same_params(in, setup_.params, /*ignore_validation=*/true);
    Population pop = Population::from_json(in["population"]);
    if (pop.graph.observation_size != population_.graph.observation_size ||
        pop.graph.actions.size() != population_.graph.actions.size())
      in["population"].fail("its observation size or action count differs from this environment's");
    for (TeamRecord& rec : pop.teams) rec = TeamRecord{rec.uid, 0.0, 0};
    for (TeamRecord& rec : pop.action_records) rec = TeamRecord{rec.uid, 0.0, 0};
    if (k == 0) {
      merged = std::move(pop);
    } else {
      try {
        merged.append(pop);
      } catch (const ConfigError& e) {  // names no file: say which population did not fit
        in["population"].fail(e.what());
      }
    }
    origins.push_back({{"run_seed", in["run_seed"].json()},
                       {"generations", in["generation"].json()},
                       {"environment", in["environment"].json()}});
  }
  // Only "gegelati-1.4" keeps records of action vertices (both runs have the same rules: the
  // parameters, "evolution" included, were compared above).
  if (setup_.params.evolution != EvolutionMode::kGegelati14)
    merged.action_records.clear();
  else
    while (merged.action_records.size() < merged.graph.actions.size())
      merged.action_records.push_back({merged.next_uid++, 0.0, 0});
  population_ = std::move(merged);
  archive_ = Archive(static_cast<std::size_t>(setup_.params.archiveSize));
  best_uid_ = 0;
  best_score_ = -1e300;
  best_generation_ = -1;
  validation_scores_.clear();
  shares_.clear();
  validated_best_.reset();
  validated_best_score_ = -1e300;
  validated_best_generation_ = -1;
  // One origin is recorded as an object (as before merges existed), several as an array.
  initial_population_ = origins.size() == 1 ? origins[0] : origins;
}

}  // namespace tpgx::tpg
