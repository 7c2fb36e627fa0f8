// `plot noise`: robustness to sensor noise. Evaluates agents (TPG or PPO, each on its own forest)
// as `eval --lidar-noise SIGMA --dropout P` does, over a list of noise levels, and draws accuracy
// against the noise level as an SVG line chart; prints the figures as a Markdown table.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/agent_input.hpp"
#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "cli/ppo_commands.hpp"
#include "core/forest/config.hpp"
#include "core/forest/lidar_noise.hpp"
#include "core/train/forest_task.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/seed_range.hpp"
#include "render/line_chart.hpp"

namespace tpgx::cli {
namespace {

struct PlotNoiseOptions {
  std::vector<std::string> series;  // "[LABEL=]AGENT:ENV.json"
  std::vector<double> sigmas, dropouts;
  std::string output, json_output, seeds = "0..99", title;
  std::uint64_t noise_seed = 0;
  int threads = 0;
};

struct Series {
  std::string label, agent, env;
  bool ppo = false;
};

Series parse_series(const std::string& arg) {
  Series s;
  const std::size_t eq = arg.find('=');
  const std::string spec = eq == std::string::npos ? arg : arg.substr(eq + 1);
  const std::size_t colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size())
    throw ConfigError("plot noise: series '" + arg + "' is not [LABEL=]AGENT:ENV.json");
  s.agent = spec.substr(0, colon);
  s.env = spec.substr(colon + 1);
  s.label =
      eq == std::string::npos ? std::filesystem::path(s.agent).stem().string() : arg.substr(0, eq);
  s.ppo = is_ppo_model_file(s.agent);
  return s;
}

std::string percent(double share) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f%%", 100 * share);
  return buf;
}

int run_plot_noise(const PlotNoiseOptions& o) {
  const bool over_dropout = o.dropouts.size() > 1;
  if (over_dropout && o.sigmas.size() > 1)
    throw ConfigError("plot noise: vary one of --sigma and --dropout, not both");
  const std::vector<double> sigmas = o.sigmas.empty() ? std::vector<double>{0} : o.sigmas;
  const std::vector<double> dropouts = o.dropouts.empty() ? std::vector<double>{0} : o.dropouts;
  const std::vector<double>& levels = over_dropout ? dropouts : sigmas;
  const SeedRange seeds = parse_seed_range(o.seeds, "--seeds");
  const int threads = worker_threads(o.threads);

  render::LineChart chart;
  chart.title = !o.title.empty() ? o.title
                : over_dropout   ? "Accuracy against LiDAR beam dropout"
                                 : "Accuracy against LiDAR noise";
  chart.x_label = over_dropout ? "dropout probability per beam and step"
                               : "noise standard deviation sigma (m), clipped to [0, range]";
  chart.y_label = "accuracy on seeds " + o.seeds;
  chart.y_percent = true;
  nlohmann::ordered_json doc{{"format", "tpg-explain-noise-curves"},
                             {"version", 1},
                             {"x", over_dropout ? "dropout" : "sigma"},
                             {"seeds", {seeds.first, seeds.last}},
                             {"noise_seed", o.noise_seed},
                             {"series", nlohmann::ordered_json::array()}};
  std::vector<std::vector<train::EvalSummary>> results;
  std::vector<Series> all;
  for (std::size_t i = 0; i < o.series.size(); ++i) {
    const Series s = parse_series(o.series[i]);
    const forest::ForestConfig env = forest::load_forest_config(s.env);
    const train::PolicyFactory policy = policy_argument(s.agent, env, s.env);
    render::ChartSeries line;
    line.label = s.label + (s.ppo ? " (PPO)" : " (TPG)");
    line.colour = render::series_colour(i);
    line.dashed = !s.ppo;
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    results.emplace_back();
    for (std::size_t k = 0; k < levels.size(); ++k) {
      forest::LidarNoise noise;
      noise.sigma = over_dropout ? sigmas.front() : sigmas[k];
      noise.dropout = over_dropout ? dropouts[k] : dropouts.front();
      noise.seed = o.noise_seed;
      forest::validate_lidar_noise(noise, "--sigma", "--dropout");
      const train::EvalSummary r =
          train::evaluate(env, seeds.first, seeds.last, policy, threads, noise);
      std::cerr << s.label << ": sigma " << noise.sigma << " m, dropout " << noise.dropout << ": "
                << percent(r.accuracy) << "\n";
      line.points.emplace_back(levels[k], r.accuracy);
      points.push_back({{"sigma", noise.sigma},
                        {"dropout", noise.dropout},
                        {"accuracy", r.accuracy},
                        {"mean_final_y", r.mean_final_y},
                        {"goals", r.goals},
                        {"collisions", r.collisions},
                        {"truncations", r.truncations}});
      results.back().push_back(r);
    }
    doc["series"].push_back({{"label", s.label},
                             {"agent", s.agent},
                             {"env", s.env},
                             {"algo", s.ppo ? "ppo" : "tpg"},
                             {"points", std::move(points)}});
    chart.series.push_back(std::move(line));
    all.push_back(s);
  }
  write_file_atomic(o.output, render::line_chart_svg(chart));
  if (!o.json_output.empty()) write_file_atomic(o.json_output, doc.dump(1) + "\n");
  // The figures as a Markdown table: accuracy (mean final y) per level and series.
  std::ostringstream table;
  table << "| " << (over_dropout ? "dropout" : "sigma (m)");
  for (const Series& s : all) table << " | " << s.label << (s.ppo ? " (PPO)" : " (TPG)");
  table << " |\n|---";
  for (std::size_t i = 0; i < all.size(); ++i) table << "|---";
  table << "|\n";
  for (std::size_t k = 0; k < levels.size(); ++k) {
    table << "| " << levels[k];
    for (const auto& r : results) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s, %.2f m", percent(r[k].accuracy).c_str(),
                    r[k].mean_final_y);
      table << " | " << buf;
    }
    table << " |\n";
  }
  std::cout << table.str();
  std::cerr << "wrote " << o.output << "\n";
  return kOk;
}

void register_plot_noise_command(CLI::App& app, Registry& registry) {
  CLI::App* plot = command_family(app, "plot", "Charts as standalone SVG files");
  auto o = std::make_shared<PlotNoiseOptions>();
  CLI::App* noise = registry.add(
      *plot, "noise",
      "Robustness to sensor noise: accuracy against LiDAR noise (or dropout) for TPG agents and "
      "PPO models, each evaluated on its own forest as eval --lidar-noise does",
      [o] { return run_plot_noise(*o); });
  noise->add_option("SERIES", o->series, "agents, each as [LABEL=]AGENT:ENV.json")->required();
  noise->add_option("--sigma", o->sigmas, "noise levels sigma (m); several: the x axis")
      ->delimiter(',');
  noise->add_option("--dropout", o->dropouts, "dropout probabilities; several: the x axis")
      ->delimiter(',');
  noise->add_option("--seeds", o->seeds, "forest seeds A..B (default 0..99)");
  noise->add_option("--noise-seed", o->noise_seed, "seed of the noise streams (default 0)");
  noise->add_option("--threads", o->threads, "threads (default: all cores; same figures)")
      ->check(thread_count());
  noise->add_option("--title", o->title, "chart title");
  noise->add_option("--json", o->json_output, "also write the figures as JSON to FILE");
  noise->add_option("-o,--output", o->output, "SVG file to write")->required();
}

const CommandRegistrar kPlotNoiseCommand(66, register_plot_noise_command);

}  // namespace
}  // namespace tpgx::cli
