#pragma once
// `tpg-explain report`: one episode of an agent as a self-contained directory that opens from
// file:// with no server and no network (docs/report.md): index.html (the data embedded as JSON),
// report.js, report.css, graph.svg and trajectory.png.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/env/env_config.hpp"
#include "core/forest/config.hpp"
#include "core/ppo/model.hpp"
#include "core/tpg/agent.hpp"
#include "core/util/csv.hpp"
#include "explain/stats.hpp"

namespace tpgx::webview {

struct ReportOptions {
  std::uint64_t seed = 0;
  std::uint32_t root = 0;                // index into the agent's roots
  std::optional<SeedRange> stats_seeds;  // usage statistics; default: `seed` alone
  std::size_t fragile_count = 20;        // the most fragile decisions listed
  // Attribution and thresholds are precomputed (the page cannot compute them offline) for every
  // step of an episode of at most this many steps; for a longer one, for the fragile steps and
  // this many evenly spaced ones (the page says so for the others).
  std::size_t explained_steps_cap = 1200;
  std::string agent_origin;  // the agent's file, shown in the summary
  // The timeline strip: certified radii of every step (explain/robustness.hpp), and the
  // counterfactual rollouts (explain/whatif.hpp): kAuto runs them for a collision (where the
  // point of no return is the question), kOn always, kOff never.
  enum class Whatif { kAuto, kOn, kOff };
  Whatif whatif = Whatif::kAuto;
  std::uint32_t whatif_hold = 1;
  int threads = 1;  // for the rollouts (same results at any count)
  bool robustness = true;
  // write_report replaces a directory holding anything but a previous report's files only when
  // set (--force): it never deletes what it did not write unless asked.
  bool replace_foreign = false;
  // report --compare: what this PPO model would do at each step of the TPG agent's episode, and
  // why (Integrated Gradients at every step, sampled Shapley values at `ppo_shapley_steps`
  // steps: the fragile ones and evenly spaced ones).
  const ppo::PpoModel* compare = nullptr;
  std::string compare_origin;
  std::size_t ppo_shapley_steps = 100;
};

// The report's files, in writing order (name relative to the directory, content).
struct ReportFiles {
  std::vector<std::pair<std::string, std::string>> files;
  std::size_t steps = 0, explained_steps = 0;
  std::size_t bytes() const;
};

// Plays and traces the episode, collects the statistics, explains the chosen steps, draws the
// graph and (in a drone forest) the trajectory, and builds the page. Throws tpgx::ConfigError when
// the agent does not fit the environment or the root does not exist, std::runtime_error when
// drawing fails.
ReportFiles build_report(const tpg::Agent& agent, const env::EnvConfig& config,
                         const ReportOptions& options);

// The report of a PPO model's episode (no graph: a network has no teams): its actions, logit
// margins, Integrated Gradients at every step and Shapley values at `ppo_shapley_steps` steps.
ReportFiles build_ppo_report(const ppo::PpoModel& model, const env::EnvConfig& config,
                             const ReportOptions& options);

// The report of an agent's decisions on recorded observations of any environment (one step per
// row): graph, bids, formulas, attribution and answers; no trajectory, LiDAR fan or usage
// statistics (they need the simulator), which the page says.
ReportFiles build_observation_report(const tpg::Agent& agent, const ObservationTable& table,
                                     const ReportOptions& options);

// Throws tpgx::ConfigError when `dir` holds anything but a previous report's files (replacing
// it would delete what no report wrote): call it before any work unless the user said --force.
void check_report_directory(const std::filesystem::path& dir);

// Writes `report` to `dir` through write_directory_atomic (a reader never sees half a report).
void write_report_files(const ReportFiles& report, const std::filesystem::path& dir);
// build_report written to `dir` (checked first by check_report_directory unless
// options.replace_foreign). Returns the files written.
ReportFiles write_report(const tpg::Agent& agent, const env::EnvConfig& config,
                         const ReportOptions& options, const std::filesystem::path& dir);

// The steps whose attribution a report precomputes, ascending: all of [0, steps) when there are
// at most `cap`, else the fragile ones and `cap` evenly spaced ones (first and last included).
std::vector<std::size_t> explained_steps(std::size_t steps, const std::vector<std::size_t>& fragile,
                                         std::size_t cap);

}  // namespace tpgx::webview
