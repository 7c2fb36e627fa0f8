// Trainer's checkpoints: writing, resuming, curriculum and island starts, and opening one for
// inspection (docs/training.md lists the fields).
#include <cmath>
#include <string>
#include <vector>

#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/util/cbor_file.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::tpg {

namespace {
constexpr const char* kCheckpointFormat = "tpg-explain-checkpoint";
constexpr int kCheckpointVersion = 1;
}  // namespace

namespace {
nlohmann::json team_record_to_json(const TeamRecord& rec) {
  return {{"uid", rec.uid}, {"score_sum", rec.score_sum}, {"evaluations", rec.evaluations}};
}
// The header's scalar fields, each checked: errors name the file and the field.
struct HeaderReader {
  const std::string& origin;
  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw ConfigError(origin + ": field '" + field + "': " + reason);
  }
  const nlohmann::json& at(const nlohmann::json& o, const char* key,
                           const std::string& field) const {
    if (!o.is_object() || !o.contains(key)) fail(field, "missing");
    return o[key];
  }
  int integer(const nlohmann::json& v, const std::string& field, int min, int max) const {
    if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<std::uint64_t>() > 1U << 31) ||
        v.get<std::int64_t>() < min || v.get<std::int64_t>() > max)
      fail(field, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                      "], got " + v.dump());
    return v.get<int>();
  }
  std::uint64_t uid(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_number_unsigned()) fail(field, "expected a non-negative integer, got " + v.dump());
    return v.get<std::uint64_t>();
  }
  // Scores are finite, or -1e300 before anything was scored; never NaN.
  double score(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_number() || std::isnan(v.get<double>()))
      fail(field, "expected a number, got " + v.dump());
    return v.get<double>();
  }
};

TeamRecord team_record_from_json(const HeaderReader& in, const nlohmann::json& j,
                                 const std::string& field) {
  const double sum = in.score(in.at(j, "score_sum", field + ".score_sum"), field + ".score_sum");
  return {in.uid(in.at(j, "uid", field + ".uid"), field + ".uid"), sum,
          in.integer(in.at(j, "evaluations", field + ".evaluations"), field + ".evaluations", 0,
                     1 << 30)};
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
void check_same_params(const nlohmann::json& j, const TrainParams& wanted_params,
                       const std::string& origin, bool ignore_validation = false) {
  nlohmann::json saved = j.at("params"), wanted = train_params_to_json(wanted_params);
  std::vector<const char*> ignored = {"nbGenerations"};
  if (ignore_validation)
    ignored.insert(ignored.end(),
                   {"doValidation", "nbValidationEpisodes", "nbValidatedRootsPerGeneration"});
  for (const char* key : ignored) {
    saved.erase(key);
    wanted.erase(key);
  }
  if (saved != wanted)
    throw ConfigError(origin +
                      ": field 'params': the checkpoint was written with other parameters");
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
  try {
    CheckpointContents c{Population::from_json(j.at("population"), origin), std::move(j)};
    c.header.erase("population");
    c.header.erase("archive");
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(origin + ": damaged checkpoint: " + e.what());
  }
}

void Trainer::load_checkpoint(const std::filesystem::path& path) {
  const std::string origin = path.string();
  const nlohmann::json j = read_checkpoint(origin);
  try {
    if (j.at("run_seed") != setup_.run_seed)
      throw ConfigError(origin +
                        ": field 'run_seed': the checkpoint was written with another --seed");
    check_same_params(j, setup_.params, origin);
    if (j.at("environment") != setup_.environment_description)
      throw ConfigError(
          origin + ": field 'environment': the checkpoint was written for another environment");
    const HeaderReader in{origin};
    population_ = Population::from_json(in.at(j, "population", "population"), origin);
    archive_ = Archive::from_json(in.at(j, "archive", "archive"), origin,
                                  static_cast<std::size_t>(setup_.params.archiveSize),
                                  population_.graph.observation_size);
    constexpr int kMaxGeneration = 1 << 30;
    generation_ = in.integer(in.at(j, "generation", "generation"), "generation", 0, kMaxGeneration);
    best_uid_ = in.uid(in.at(j, "best_uid", "best_uid"), "best_uid");
    best_score_ = in.score(in.at(j, "best_score", "best_score"), "best_score");
    best_generation_ = in.integer(in.at(j, "best_generation", "best_generation"), "best_generation",
                                  -1, generation_);
    initial_population_ =
        j.contains("initial_population") ? j["initial_population"] : nlohmann::json();
    if (setup_.params.doValidation) {
      const nlohmann::json& v = in.at(j, "validation", "validation");
      validation_scores_.clear();
      const nlohmann::json& scores = in.at(v, "scores", "validation.scores");
      if (!scores.is_array()) in.fail("validation.scores", "expected an array");
      for (const auto& entry : scores) {
        if (!entry.is_array() || entry.size() != 2)
          in.fail("validation.scores", "expected [uid, score] pairs, got " + entry.dump());
        validation_scores_[in.uid(entry[0], "validation.scores")] =
            in.score(entry[1], "validation.scores");
      }
      validated_best_score_ =
          in.score(in.at(v, "best_score", "validation.best_score"), "validation.best_score");
      validated_best_generation_ =
          in.integer(in.at(v, "best_generation", "validation.best_generation"),
                     "validation.best_generation", -1, generation_);
      validated_best_record_ = team_record_from_json(
          in, in.at(v, "best_record", "validation.best_record"), "validation.best_record");
      validated_best_.reset();
      const nlohmann::json& policy = in.at(v, "best_policy", "validation.best_policy");
      if (!policy.is_null())
        validated_best_ = agent_from_json(policy, origin + ": field 'validation.best_policy'");
    }
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(origin + ": damaged checkpoint: " + e.what());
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
    try {
      check_same_params(j, setup_.params, origin, /*ignore_validation=*/true);
      Population pop = Population::from_json(j.at("population"), origin);
      if (pop.graph.observation_size != population_.graph.observation_size ||
          pop.graph.actions.size() != population_.graph.actions.size())
        throw ConfigError(origin +
                          ": field 'population': its observation size or action count differs "
                          "from this environment's");
      for (TeamRecord& rec : pop.teams) rec = TeamRecord{rec.uid, 0.0, 0};
      for (TeamRecord& rec : pop.action_records) rec = TeamRecord{rec.uid, 0.0, 0};
      if (k == 0)
        merged = std::move(pop);
      else
        merged.append(pop);
      origins.push_back({{"run_seed", j.at("run_seed")},
                         {"generations", j.at("generation")},
                         {"environment", j.at("environment")}});
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(origin + ": damaged checkpoint: " + e.what());
    } catch (const ConfigError& e) {
      if (std::string(e.what()).rfind(origin, 0) == 0) throw;  // already names the file
      throw ConfigError(origin + ": field 'population': " + e.what());
    }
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
  validated_best_.reset();
  validated_best_score_ = -1e300;
  validated_best_generation_ = -1;
  // One origin is recorded as an object (as before merges existed), several as an array.
  initial_population_ = origins.size() == 1 ? origins[0] : origins;
}

}  // namespace tpgx::tpg
