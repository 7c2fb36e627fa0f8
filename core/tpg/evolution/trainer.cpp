#include "core/tpg/evolution/trainer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <set>

#include <mutex>

#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/evolution/evaluation_episode.hpp"
#include "core/tpg/evolution/gegelati_population.hpp"
#include "core/tpg/evolution/result_codec.hpp"
#include "core/tpg/evolution/selection_rules.hpp"
#include "core/util/thread_pool.hpp"

namespace tpgx::tpg {

namespace {
// Stream tags keep the hashed streams of different purposes apart.
enum StreamTag : std::uint64_t {
  kInitStream = 1,
  kPopulateStream = 2,
  kEvalStream = 3,
  kSeedStream = 4,
  kValidationSeedStream = 5
};

// One evaluation job: an episode of a root (a team, or with evolution "gegelati-1.4" also an
// action without incoming edge) and the record its result goes to.
struct Job {
  VertexRef root;
  TeamRecord* record;
  int iteration;
};

// actionProfileNiches: the best root team of each niche, from every root team's action counts
// over this generation's episodes (summed in job order).
std::vector<std::uint32_t> niche_elites_of(const Population& pop, const std::vector<Job>& jobs,
                                           const std::vector<EpisodeResult>& results) {
  const std::vector<std::uint32_t> roots = pop.root_teams();
  std::vector<std::size_t> slot(pop.graph.teams.size(), 0);
  for (std::size_t i = 0; i < roots.size(); ++i) slot[roots[i]] = i;
  std::vector<std::vector<std::uint32_t>> counts(
      roots.size(), std::vector<std::uint32_t>(pop.graph.actions.size(), 0));
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (!jobs[j].root.is_team()) continue;
    std::vector<std::uint32_t>& sum = counts[slot[jobs[j].root.index]];
    for (std::size_t a = 0; a < sum.size(); ++a) sum[a] += results[j].action_counts[a];
  }
  return niche_elites(pop, roots, counts);
}

// fitnessSharing: adds this generation's shares of every evaluated root team to `shares`, each
// raised to `exponent` (fitnessSharingExponent).
void add_shares(std::map<std::uint64_t, SharedRecord>& shares, const std::vector<Job>& jobs,
                const std::vector<EpisodeResult>& results, int nb_forests, double exponent) {
  // Root teams only: the default rules have no action roots (and gegelati-1.4 refuses the key).
  std::vector<int> forest;
  std::vector<double> score;
  std::vector<std::uint64_t> uid;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (!jobs[j].root.is_team()) continue;
    forest.push_back(jobs[j].iteration);
    score.push_back(results[j].score);
    uid.push_back(jobs[j].record->uid);
  }
  const std::vector<double> share = forest_shares(forest, score, nb_forests, exponent);
  std::map<std::uint64_t, double> generation;
  for (std::size_t j = 0; j < share.size(); ++j) generation[uid[j]] += share[j];
  for (const auto& [id, sum] : generation) {
    SharedRecord& rec = shares[id];
    rec.sum += sum;
    rec.generations += 1;
  }
}

// Drops the entries (by team uid) of teams no longer in `pop`: a removed team never returns.
template <class Value>
void forget_removed_teams(std::map<std::uint64_t, Value>& by_uid, const Population& pop) {
  std::set<std::uint64_t> alive;
  for (const TeamRecord& rec : pop.teams) alive.insert(rec.uid);
  std::erase_if(by_uid, [&](const auto& entry) { return !alive.count(entry.first); });
}

// The jobs this process runs (all of them when it is alone).
bool runs_here(const JobDistribution* distribution, std::size_t job) {
  return !distribution || distribution->owner(job) == distribution->rank();
}
}  // namespace

std::uint64_t validation_seed(std::uint64_t run_seed, int episode) {
  return hash_seq({kValidationSeedStream, run_seed, static_cast<std::uint64_t>(episode)}) |
         (1ULL << 63);
}

std::uint64_t training_seed(std::uint64_t run_seed, int generation, int iteration) {
  return hash_seq({kSeedStream, run_seed, static_cast<std::uint64_t>(generation),
                   static_cast<std::uint64_t>(iteration)}) |
         (1ULL << 63);
}

Trainer::Trainer(TrainerSetup setup)
    : setup_(std::move(setup)),
      pool_(std::make_unique<ThreadPool>(std::max(1, setup_.threads))),
      archive_(static_cast<std::size_t>(setup_.params.archiveSize)) {
  auto env = setup_.make_environment();
  std::vector<std::string> labels;
  labels.reserve(static_cast<std::size_t>(env->nb_actions()));
  for (int a = 0; a < env->nb_actions(); ++a) labels.push_back(env->action_label(a));
  if (setup_.params.pMirrorEdge > 0 &&
      (!setup_.mirror ||
       setup_.mirror->input.size() != static_cast<std::size_t>(env->observation_size()) ||
       setup_.mirror->action.size() != static_cast<std::size_t>(env->nb_actions())))
    throw ConfigError(
        "params: field 'pMirrorEdge': this environment has no mirror of its inputs and actions "
        "(the drone forest has one, without lidar_sector_minima)");
  Rng rng(hash_seq({kInitStream, setup_.run_seed}));
  population_ = initial_population(setup_.params, labels, env->observation_size(), rng);
}

GenerationReport Trainer::run_generation() {
  const auto start = std::chrono::steady_clock::now();
  GenerationReport report;
  report.generation = generation_;
  Rng populate_rng(
      hash_seq({kPopulateStream, setup_.run_seed, static_cast<std::uint64_t>(generation_)}));
  report.uniqueness_give_ups = populate(population_, setup_.params, archive_, populate_rng,
                                        setup_.mirror ? &*setup_.mirror : nullptr);
  evaluate(report);
  decimate();
  keep_best_by_training_score();
  const bool gegelati = setup_.params.evolution == EvolutionMode::kGegelati14;
  if (setup_.params.doValidation) validate(report);
  report.best_ever = best_score();
  report.nb_roots = static_cast<int>(gegelati ? gegelati_root_count(population_)
                                              : population_.root_teams().size());
  report.nb_teams = static_cast<int>(population_.graph.teams.size());
  report.nb_programs = static_cast<int>(population_.graph.programs.size());
  ++generation_;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

void Trainer::keep_best_by_training_score() {
  // Keep the best root until a root scores strictly higher or it is removed.
  const std::optional<VertexRef> candidate =
      best_root_candidate(population_, setup_.params.evolution);
  if (!candidate) return;
  std::optional<VertexRef> kept = population_.vertex_of_uid(best_uid_);
  if (replaces_kept_root(population_, kept, *candidate)) {
    kept = candidate;
    best_generation_ = generation_;
  }
  best_uid_ = population_.record_of(*kept).uid;
  best_score_ = population_.record_of(*kept).score();
}

void Trainer::validate(GenerationReport& report) {
  const TrainParams& p = setup_.params;
  forget_removed_teams(validation_scores_, population_);

  std::vector<std::uint32_t> candidates;
  for (std::uint32_t r : population_.root_teams()) {
    const TeamRecord& rec = population_.teams[r];
    if (rec.evaluations > 0 && !validation_scores_.count(rec.uid)) candidates.push_back(r);
  }
  std::stable_sort(candidates.begin(), candidates.end(), [&](std::uint32_t a, std::uint32_t b) {
    return population_.teams[a].score() > population_.teams[b].score();
  });
  if (candidates.size() > static_cast<std::size_t>(p.nbValidatedRootsPerGeneration))
    candidates.resize(static_cast<std::size_t>(p.nbValidatedRootsPerGeneration));
  if (candidates.empty()) return;

  const std::size_t episodes = static_cast<std::size_t>(p.nbValidationEpisodes);
  const CompiledAgent compiled = compile_agent(population_.graph);
  std::vector<double> scores(candidates.size() * episodes);
  pool_->parallel_for(scores.size(), [&](int) {
    return [&,
            env = setup_.make_validation_environment ? setup_.make_validation_environment()
                                                     : setup_.make_environment(),
            state = DecisionState(compiled)](std::size_t j) mutable {
      if (!runs_here(setup_.distribution.get(), j)) return;
      const VertexRef root{VertexRef::kTeam, candidates[j / episodes]};
      env->reset(validation_seed(setup_.run_seed, static_cast<int>(j % episodes)));
      bool done = false;
      for (int step = 0; !done && step < p.maxNbActionsPerEval; ++step)
        done = env->step(decide(compiled, state, root, env->observation()).action_id);
      scores[j] = env->score();
    };
  });
  if (JobDistribution* d = setup_.distribution.get()) {
    std::vector<std::string> shared(scores.size());
    for (std::size_t j = 0; j < scores.size(); ++j)
      if (runs_here(d, j)) shared[j] = encode_scores({scores[j]});
    const auto exchange_start = std::chrono::steady_clock::now();
    d->share(shared);
    report.exchange_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - exchange_start).count();
    for (std::size_t j = 0; j < scores.size(); ++j) {
      report.exchanged_bytes += shared[j].size();
      scores[j] = decode_scores(shared[j]).at(0);
    }
  }
  // Candidates are in training-score order, so a tie goes to the better training score.
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    double sum = 0;
    for (std::size_t e = 0; e < episodes; ++e) sum += scores[c * episodes + e];
    const double mean = sum / static_cast<double>(episodes);
    const TeamRecord& rec = population_.teams[candidates[c]];
    validation_scores_[rec.uid] = mean;
    if (mean > validated_best_score_) {
      validated_best_score_ = mean;
      validated_best_generation_ = generation_;
      validated_best_record_ = rec;
      validated_best_ = extract_policy(population_.graph, {VertexRef::kTeam, candidates[c]});
    }
  }
  report.validated = static_cast<int>(candidates.size());
}

void Trainer::evaluate(GenerationReport& report) {
  const TrainParams& p = setup_.params;
  const bool gegelati = p.evolution == EvolutionMode::kGegelati14;
  // GEGELATI's root order: the action vertices (made first) before the teams.
  std::vector<std::pair<VertexRef, TeamRecord*>> roots;
  if (gegelati)
    for (std::uint32_t a : population_.root_actions())
      roots.emplace_back(VertexRef{VertexRef::kAction, a}, &population_.action_records[a]);
  for (std::uint32_t t : population_.root_teams())
    roots.emplace_back(VertexRef{VertexRef::kTeam, t}, &population_.teams[t]);
  std::vector<Job> jobs;
  for (const auto& [root, record] : roots) {
    if (record->evaluations >= p.maxNbEvaluationPerPolicy) continue;
    for (int i = 0; i < p.nbIterationsPerPolicyEvaluation; ++i) jobs.push_back({root, record, i});
  }
  const CompiledAgent compiled = compile_agent(population_.graph);
  std::vector<EpisodeResult> results(jobs.size());
  const std::size_t nb_counts = p.actionProfileNiches ? population_.graph.actions.size() : 0;
  for (EpisodeResult& r : results) r.action_counts.assign(nb_counts, 0);
  const bool archiving = p.archiveSize > 0 && p.archivingProbability > 0 && !jobs.empty();
  const std::size_t reservoir =
      archiving ? (static_cast<std::size_t>(p.archiveSize) + jobs.size() - 1) / jobs.size() : 0;
  // GEGELATI's archive keeps the newest archiveSize records of the generation: a finished job's
  // records are freed once later finished jobs hold that many (they could never reach it).
  std::mutex finished_mutex;
  std::vector<std::size_t> finished_records(jobs.size(), 0);
  std::vector<char> finished(jobs.size(), 0);
  auto forget_unreachable = [&](std::size_t job) {
    std::lock_guard lock(finished_mutex);
    finished[job] = 1;
    finished_records[job] = results[job].record_count();
    std::size_t later = 0;
    for (std::size_t k = jobs.size(); k-- > 0;) {
      if (!finished[k]) continue;
      if (later >= static_cast<std::size_t>(p.archiveSize)) results[k].forget_records();
      later += finished_records[k];
    }
  };
  pool_->parallel_for(jobs.size(), [&](int) {
    return [&, env = setup_.make_environment(),
            state = DecisionState(compiled)](std::size_t j) mutable {
      if (!runs_here(setup_.distribution.get(), j)) return;
      const Job& job = jobs[j];
      Rng rng(hash_seq({kEvalStream, setup_.run_seed, static_cast<std::uint64_t>(generation_),
                        job.record->uid, static_cast<std::uint64_t>(job.iteration)}));
      const std::uint64_t forest = training_seed(setup_.run_seed, generation_, job.iteration);
      if (!gegelati) {
        run_sampled_episode(compiled, state, *env, job.root, forest, p.maxNbActionsPerEval,
                            reservoir, rng, results[j]);
      } else {
        run_recorded_episode(compiled, state, *env, job.root, forest, p.maxNbActionsPerEval,
                             archiving ? p.archivingProbability : 0.0, rng, results[j]);
        if (archiving) forget_unreachable(j);
      }
    };
  });
  if (JobDistribution* d = setup_.distribution.get()) {
    // Every process learns every result, bit for bit, before anything depends on them.
    std::vector<std::string> shared(jobs.size());
    for (std::size_t j = 0; j < jobs.size(); ++j)
      if (runs_here(d, j)) shared[j] = encode_result(results[j]);
    const auto exchange_start = std::chrono::steady_clock::now();
    d->share(shared);
    report.exchange_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - exchange_start).count();
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      report.exchanged_bytes += shared[j].size();
      if (!runs_here(d, j))
        results[j] = decode_result(shared[j], static_cast<std::size_t>(compiled.observation_size),
                                   nb_counts);
    }
  }

  // Combine in job order: scores, steps, archive records.
  std::vector<std::vector<double>> observations;
  std::vector<ArchiveRecord> records;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    TeamRecord& rec = *jobs[j].record;
    rec.score_sum += results[j].score;
    rec.evaluations += 1;
    report.env_steps += results[j].steps;
    for (std::size_t s = 0; s < results[j].observations.size(); ++s) {
      const std::uint32_t o = static_cast<std::uint32_t>(observations.size());
      observations.push_back(std::move(results[j].observations[s]));
      for (const auto& [program, bid] : results[j].bids[s])
        records.push_back({o, population_.program_uids[program], bid});
    }
  }
  archive_.add(observations, records);
  if (p.fitnessSharing) add_shares(shares_, jobs, results, p.nbIterationsPerPolicyEvaluation,
                                     p.fitnessSharingExponent);
  if (p.actionProfileNiches) {
    spared_ = niche_elites_of(population_, jobs, results);
    report.niche_elites = static_cast<int>(spared_.size());
  }
  double sum = 0, best = -1e300, worst = 1e300;
  int counted = 0;
  for (const auto& [root, record] : roots) {
    const TeamRecord& rec = *record;
    if (rec.evaluations == 0) continue;
    sum += rec.score();
    best = std::max(best, rec.score());
    worst = std::min(worst, rec.score());
    ++counted;
  }
  report.best_score = counted ? best : 0;
  report.min_score = counted ? worst : 0;
  report.mean_score = counted ? sum / counted : 0;
}

void Trainer::decimate() {
  const bool sharing = setup_.params.fitnessSharing;
  // fitnessSharing: a root never evaluated has no share and ranks lowest, as an unscored root
  // does by score.
  std::vector<double> ranking(sharing ? population_.teams.size() : 0, -1e300);
  for (std::size_t t = 0; t < ranking.size(); ++t)
    if (const auto it = shares_.find(population_.teams[t].uid); it != shares_.end())
      ranking[t] = it->second.sum / it->second.generations;
  population_.remove_teams(
      teams_to_remove(population_, setup_.params, spared_, sharing ? &ranking : nullptr));
  spared_.clear();
  if (sharing) forget_removed_teams(shares_, population_);
}

double Trainer::best_score() const {
  return setup_.params.doValidation ? validated_best_score_ : best_score_;
}

Agent Trainer::best_agent() const {
  if (setup_.params.doValidation) {
    if (!validated_best_) throw std::runtime_error("no validated root yet");
    Agent agent = with_provenance(*validated_best_, validated_best_record_);
    agent.provenance["best_found_in_generation"] = validated_best_generation_;
    agent.provenance["validation"] = {{"episodes", setup_.params.nbValidationEpisodes},
                                      {"score", validated_best_score_},
                                      {"seeds", "validation_seed(run_seed, episode)"}};
    return agent;
  }
  const std::optional<VertexRef> kept = population_.vertex_of_uid(best_uid_);
  if (!kept) throw std::runtime_error("no evaluated root yet");
  return with_provenance(extract_policy(population_.graph, *kept), population_.record_of(*kept));
}

nlohmann::json Trainer::run_identity() const {
  nlohmann::json run = {{"run_seed", setup_.run_seed},
                        {"params", train_params_to_json(setup_.params)},
                        {"environment", setup_.environment_description},
                        {"generation", generation_}};
  if (!setup_.teacher_description.is_null()) run["teacher"] = setup_.teacher_description;
  if (!initial_population_.is_null()) run["initial_population"] = initial_population_;
  return run;
}

Agent Trainer::with_provenance(Agent agent, const TeamRecord& rec) const {
  agent.provenance = run_provenance(run_identity(), rec);
  agent.provenance["best_found_in_generation"] = best_generation_;
  return agent;
}

nlohmann::json run_provenance(const nlohmann::json& run, const TeamRecord& root) {
  nlohmann::json p = {{"tool", "tpg-explain"},
                      {"method", "tpg-evolution"},
                      {"run_seed", run.at("run_seed")},
                      {"params", run.at("params")},
                      {"environment", run.at("environment")},
                      {"generations_run", run.at("generation")},
                      {"score", root.score()},
                      {"evaluations", root.evaluations}};
  if (run.contains("teacher")) p["teacher"] = run["teacher"];
  if (run.contains("initial_population")) p["initial_population"] = run["initial_population"];
  return p;
}

}  // namespace tpgx::tpg
