// tpg-explain report: one episode as a self-contained HTML directory (webview/, docs/report.md).
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/agent_input.hpp"
#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "cli/output_path.hpp"
#include "core/env/env_config.hpp"
#include "core/forest/config.hpp"
#include "core/ppo/model.hpp"
#include "core/util/csv.hpp"
#include "core/util/json_config.hpp"
#include "explain/stats.hpp"
#include "webview/report.hpp"

namespace tpgx::cli {
namespace {

struct ReportArgs {
  std::string agent, env, output, stats_seeds, compare, observations, whatif = "auto";
  int threads = 0;
  webview::ReportOptions options;
};

webview::ReportFiles build(ReportArgs& a) {
  a.options.agent_origin = a.agent;
  a.options.whatif = a.whatif == "on"    ? webview::ReportOptions::Whatif::kOn
                     : a.whatif == "off" ? webview::ReportOptions::Whatif::kOff
                                         : webview::ReportOptions::Whatif::kAuto;
  a.options.threads = worker_threads(a.threads);
  if (!a.observations.empty()) {
    if (!a.env.empty() || !a.compare.empty() || !a.stats_seeds.empty())
      throw ConfigError(
          "report --observations: --env, --compare and --stats-seeds need the simulator");
    const ObservationTable table = read_observation_csv(a.observations);
    const tpg::Agent agent = load_agent_for_observations(a.agent, table.width);
    return webview::build_observation_report(agent, table, a.options);
  }
  if (a.env.empty()) throw ConfigError("report: --env ENV.json is required (or --observations)");
  const env::EnvConfig config = env::load_env_config(a.env);
  if (!a.stats_seeds.empty())
    a.options.stats_seeds = parse_seed_range(a.stats_seeds, "--stats-seeds");
  if (ppo::is_model_file(a.agent)) {
    if (!a.compare.empty()) throw ConfigError("report --compare takes a TPG agent first");
    return webview::build_ppo_report(ppo::load_model(a.agent), config, a.options);
  }
  const tpg::Agent agent = load_agent_argument(a.agent);
  std::optional<ppo::PpoModel> model;
  if (!a.compare.empty()) {
    if (!ppo::is_model_file(a.compare))
      throw ConfigError(a.compare + ": --compare takes a PPO model file (docs/ppo.md)");
    model.emplace(ppo::load_model(a.compare));
    a.options.compare = &*model;
    a.options.compare_origin = a.compare;
  }
  return webview::build_report(agent, config, a.options);
}

int run_report(ReportArgs a) {
  const auto start = std::chrono::steady_clock::now();
  refuse_output_over_input(a.output, {a.agent, a.env, a.compare, a.observations});
  if (!a.options.replace_foreign) webview::check_report_directory(a.output);
  const webview::ReportFiles report = build(a);
  webview::write_report_files(report, a.output);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "report: " << report.steps << " steps, attribution for " << report.explained_steps
            << " of them, " << report.bytes() / 1024 << " KiB in " << seconds << " s\n";
  std::cout << (std::filesystem::absolute(a.output) / "index.html").string() << "\n";
  return kOk;
}

void register_report_commands(CLI::App& app, Registry& registry) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* report = registry.add(
      app, "report", "Write an HTML report of one episode (a directory that opens offline)",
      [a] { return run_report(*a); });
  report
      ->add_option("agent", a->agent,
                   "Agent (.json, or a GEGELATI .dot file), or a PPO model (.json)")
      ->required()
      ->check(CLI::ExistingFile);
  report->add_option("--env", a->env, "Environment config (JSON)")->check(CLI::ExistingFile);
  report
      ->add_option("--compare", a->compare,
                   "PPO model: on the TPG agent's episode, what it would do at each step and "
                   "why (Integrated Gradients and sampled Shapley values)")
      ->check(CLI::ExistingFile);
  report->add_option("--ppo-shapley-steps", a->options.ppo_shapley_steps,
                     "PPO Shapley values for the fragile steps and N evenly spaced ones "
                     "(default 100; Integrated Gradients are computed for every step)");
  report
      ->add_option("--observations", a->observations,
                   "OBS.csv: a report of the agent's decisions on recorded observations of any "
                   "environment (one row per step), without --env")
      ->check(CLI::ExistingFile);
  report->add_option("--seed", a->options.seed, "Forest seed (default 0)")->check(integer_in(0));
  report->add_option("--root", a->options.root, "Root index (default 0)")
      ->check(integer_in(0, 2147483647));
  report->add_option("-o,--output", a->output, "Report directory to write (replaced atomically)")
      ->required();
  report->add_flag("--force", a->options.replace_foreign,
                   "Replace -o even when it holds files that no report writes");
  report->add_option("--stats-seeds", a->stats_seeds,
                     "Seeds A..B of the usage statistics (default: --seed)");
  report->add_option("--fragile", a->options.fragile_count,
                     "How many fragile decisions to list (default 20)");
  report->add_option(
      "--explain-steps", a->options.explained_steps_cap,
      "Precompute attribution for every step up to N steps, else for the fragile ones and N evenly "
      "spaced ones (default 1200)");
  report
      ->add_option("--whatif", a->whatif,
                   "Counterfactual rollouts for the timeline strip (critical steps, point of no "
                   "return): auto (for a collision, the default), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  report->add_option("--whatif-hold", a->options.whatif_hold,
                     "Hold each alternative for H steps (default 1)");
  report->add_flag(
      "--no-robustness", [a](std::int64_t) { a->options.robustness = false; },
      "Leave out the certified radius of every step");
  report
      ->add_option("--threads", a->threads,
                   "Threads for the rollouts (default: all cores; same report)")
      ->check(thread_count());
}

const CommandRegistrar kReportCommands(70, register_report_commands);

}  // namespace
}  // namespace tpgx::cli
