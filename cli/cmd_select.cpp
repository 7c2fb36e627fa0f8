// tpg-explain select: the agent of a training run chosen on held-out forests. Every root of the
// checkpoint's population is evaluated on the same forests and the best one's policy is saved,
// with the run's provenance and how it was chosen.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>

#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "cli/output_path.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/train/root_selection.hpp"
#include "core/util/json_config.hpp"
#include "core/util/seed_range.hpp"

namespace tpgx::cli {
namespace {

struct SelectOptions {
  std::string checkpoint, env, seeds = "1000..1499", output;
  int threads = 0, top = 10;
  bool json = false;
};

nlohmann::json candidate_json(const train::RootCandidate& c) {
  return {{"team", c.team},
          {"uid", c.uid},
          {"training_score", c.training_score},
          {"evaluations", c.evaluations},
          {"accuracy", c.accuracy},
          {"distance", c.mean_final_y}};
}

int run_select(const SelectOptions& o) {
  refuse_output_over_input(o.output, {o.checkpoint, o.env});
  const forest::ForestConfig env = forest::load_forest_config(o.env);
  const SeedRange seeds = parse_seed_range(o.seeds, "--seeds");
  const tpg::CheckpointContents ck = tpg::read_checkpoint_contents(o.checkpoint);
  if (ck.population.graph.observation_size != env.observation_size() ||
      static_cast<int>(ck.population.graph.actions.size()) != env.nb_actions)
    throw ConfigError(o.checkpoint +
                      ": field 'population': its observation size or action count "
                      "differs from " +
                      o.env + "'s");
  if (seeds.first < 100)
    std::cerr << "note: --seeds " << o.seeds
              << " overlaps the study's evaluation forests 0..99; a choice made on them makes "
                 "their evaluation optimistic\n";
  const int threads = worker_threads(o.threads);
  const bool tty = ::isatty(STDERR_FILENO);
  const train::RootSelection sel =
      train::select_root(ck.population, env, seeds.first, seeds.last, threads,
                         [&](std::size_t done, std::size_t total) {
                           if (tty)
                             std::cerr << "\r\033[Kroot " << done << "/" << total << std::flush;
                           else if (done % 25 == 0 || done == total)
                             std::cerr << "evaluated " << done << "/" << total << " roots\n";
                         });
  if (tty) std::cerr << "\n";
  const train::RootCandidate& best = sel.ranking.front();

  tpg::Agent agent = sel.best;
  agent.provenance = tpg::run_provenance(ck.header, ck.population.teams[best.team]);
  agent.provenance["selection"] = {{"rule", "best accuracy of every root, then distance"},
                                   {"seeds", {seeds.first, seeds.last}},
                                   {"environment", forest::forest_config_to_json(env)},
                                   {"candidates", sel.ranking.size()},
                                   {"accuracy", best.accuracy},
                                   {"distance", best.mean_final_y},
                                   {"root_uid", best.uid}};
  tpg::save_agent(agent, o.output);

  const std::size_t shown =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(o.top, 1)), sel.ranking.size());
  if (o.json) {
    nlohmann::json ranking = nlohmann::json::array();
    for (std::size_t i = 0; i < shown; ++i) ranking.push_back(candidate_json(sel.ranking[i]));
    std::cout << nlohmann::json{{"checkpoint", o.checkpoint},
                                {"seeds", {seeds.first, seeds.last}},
                                {"candidates", sel.ranking.size()},
                                {"best", ranking},
                                {"output", o.output}}
                     .dump(1)
              << "\n";
    return kOk;
  }
  std::printf("%zu roots of generation %d on %llu forests (seeds %llu..%llu); the best %zu:\n",
              sel.ranking.size(), ck.header.at("generation").get<int>(),
              static_cast<unsigned long long>(seeds.count()),
              static_cast<unsigned long long>(seeds.first),
              static_cast<unsigned long long>(seeds.last), shown);
  std::printf("  team     uid  training score  evaluations  accuracy  distance\n");
  for (std::size_t i = 0; i < shown; ++i) {
    const train::RootCandidate& c = sel.ranking[i];
    std::printf("%6u %7llu %15.3f %12d %8.1f%% %7.2f m\n", c.team,
                static_cast<unsigned long long>(c.uid), c.training_score, c.evaluations,
                100.0 * c.accuracy, c.mean_final_y);
  }
  std::printf("wrote %s: accuracy: %.1f%% distance: %.2f m\n", o.output.c_str(),
              100.0 * best.accuracy, best.mean_final_y);
  return kOk;
}

void register_select_commands(CLI::App& app, Registry& registry) {
  auto o = std::make_shared<SelectOptions>();
  CLI::App* sel = registry.add(
      app, "select", "Choose a run's agent on held-out forests: the best root of a checkpoint",
      [o] { return run_select(*o); });
  sel->add_option("CHECKPOINT", o->checkpoint, "a training run's checkpoint.cbor")
      ->required()
      ->check(CLI::ExistingFile);
  sel->add_option("--env", o->env, "environment config JSON of the selection forests")
      ->required()
      ->check(CLI::ExistingFile);
  sel->add_option("--seeds", o->seeds,
                  "selection forest seeds A..B (default 1000..1499; keep them apart from the "
                  "evaluation forests 0..99)");
  sel->add_option("-o,--output", o->output, "agent file to write")->required();
  sel->add_option("--threads", o->threads, "worker threads (default: all cores)")
      ->check(thread_count());
  sel->add_option("--top", o->top, "how many of the best roots to list (default 10)")
      ->check(integer_in(1, 2147483647));
  sel->add_flag("--json", o->json, "the ranking as JSON on stdout");
}

const CommandRegistrar kSelectCommands(35, register_select_commands);

}  // namespace
}  // namespace tpgx::cli
