// tpg-explain seed-stats: each figure of a run table (docs/run-table-format.md) aggregated over
// the runs (seeds) of each group as rliable does for one task: median, interquartile mean, mean,
// each with a percentile-bootstrap confidence interval, plus the range and every run's value.
#include <cstdio>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "core/util/json_config.hpp"
#include "core/util/run_statistics.hpp"
#include "core/util/run_table.hpp"

namespace tpgx::cli {
namespace {

struct SeedStatsOptions {
  std::string table;
  int reps = 50000;
  double confidence = 0.95;
  std::uint64_t seed = 0;
  bool json = false;
};

std::string joined(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? separator : "") + parts[i];
  return out;
}

nlohmann::json interval_json(const Interval& i) { return nlohmann::json::array({i.low, i.high}); }

int run_seed_stats(const SeedStatsOptions& o) {
  if (o.reps < 1) throw ConfigError("--reps: must be at least 1");
  if (!(o.confidence > 0 && o.confidence < 1))
    throw ConfigError("--confidence: must lie strictly between 0 and 1");
  const RunTable table = read_run_table(o.table);
  // Groups in order of first appearance; the runs of each in file order.
  std::vector<std::vector<std::string>> groups;
  std::map<std::vector<std::string>, std::vector<const RunTable::Row*>> runs;
  for (const RunTable::Row& row : table.rows) {
    if (!runs.count(row.group)) groups.push_back(row.group);
    runs[row.group].push_back(&row);
  }
  const BootstrapSettings settings{o.reps, o.confidence, o.seed};
  nlohmann::json out = nlohmann::json::array();
  if (!o.json) {
    std::printf(
        "%s over seeds: median, interquartile mean (IQM) and mean, each with its %.0f%% "
        "percentile-bootstrap interval (%d resamples)\n\n",
        o.table.c_str(), 100 * o.confidence, o.reps);
    std::printf(
        "| %s | figure | runs | median [CI] | IQM [CI] | mean [CI] | min..max | runs "
        "(seed: value) |\n|",
        table.group_columns.empty() ? "group" : joined(table.group_columns, " | ").c_str());
    for (std::size_t c = 0; c < std::max<std::size_t>(table.group_columns.size(), 1) + 7; ++c)
      std::printf("---|");
    std::printf("\n");
  }
  for (const auto& group : groups) {
    const auto& rows = runs[group];
    for (std::size_t f = 0; f < table.figure_columns.size(); ++f) {
      std::vector<double> values;
      std::string each;
      nlohmann::json per_run = nlohmann::json::array();
      for (const RunTable::Row* row : rows) {
        values.push_back(row->figures[f]);
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%llu: %.4g", each.empty() ? "" : ", ",
                      static_cast<unsigned long long>(row->seed), row->figures[f]);
        each += buf;
        per_run.push_back({{"seed", row->seed}, {"value", row->figures[f]}});
      }
      const RunSummary s = summarize_runs(values, settings);
      if (o.json) {
        nlohmann::json g = nlohmann::json::object();
        for (std::size_t c = 0; c < group.size(); ++c) g[table.group_columns[c]] = group[c];
        out.push_back(
            {{"group", g},
             {"figure", table.figure_columns[f]},
             {"runs", s.runs},
             {"median", s.median},
             {"median_interval", interval_json(s.median_interval)},
             {"interquartile_mean", s.interquartile_mean},
             {"interquartile_mean_interval", interval_json(s.interquartile_mean_interval)},
             {"mean", s.mean},
             {"mean_interval", interval_json(s.mean_interval)},
             {"min", s.min},
             {"max", s.max},
             {"values", per_run}});
        continue;
      }
      std::printf(
          "| %s | %s | %zu | %.4g [%.4g, %.4g] | %.4g [%.4g, %.4g] | %.4g [%.4g, %.4g] "
          "| %.4g..%.4g | %s |\n",
          group.empty() ? "all" : joined(group, " | ").c_str(), table.figure_columns[f].c_str(),
          s.runs, s.median, s.median_interval.low, s.median_interval.high, s.interquartile_mean,
          s.interquartile_mean_interval.low, s.interquartile_mean_interval.high, s.mean,
          s.mean_interval.low, s.mean_interval.high, s.min, s.max, each.c_str());
    }
  }
  if (o.json)
    std::cout << nlohmann::json{{"table", o.table},
                                {"bootstrap",
                                 {{"reps", o.reps},
                                  {"confidence", o.confidence},
                                  {"seed", o.seed},
                                  {"method", "percentile, runs resampled with replacement"}}},
                                {"statistics", out}}
                     .dump(1)
              << "\n";
  return kOk;
}

void register_seed_stats_commands(CLI::App& app, Registry& registry) {
  auto o = std::make_shared<SeedStatsOptions>();
  CLI::App* cmd = registry.add(
      app, "seed-stats",
      "Median, interquartile mean and bootstrap intervals of per-run figures over seeds",
      [o] { return run_seed_stats(*o); });
  cmd->add_option("TABLE", o->table,
                  "run table CSV (docs/run-table-format.md): groups left of 'seed', figures right")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--reps", o->reps, "bootstrap resamples (default 50000, as rliable)");
  cmd->add_option("--confidence", o->confidence, "interval coverage (default 0.95)");
  cmd->add_option("--seed", o->seed, "seed of the resampling stream (default 0)")
      ->check(integer_in(0));
  cmd->add_flag("--json", o->json, "the statistics as JSON on stdout");
}

const CommandRegistrar kSeedStatsCommands(37, register_seed_stats_commands);

}  // namespace
}  // namespace tpgx::cli
