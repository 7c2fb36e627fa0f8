// `plot`: charts for docs and reports, as standalone SVG. `plot curves` draws learning curves
// (core/train/learning_curve.hpp files, PPO and TPG on the same axes); `plot importance` draws
// the global beam importance of a stats document (explain/importance.hpp) as a polar rose and a
// beeswarm (render/importance_chart.hpp).
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "cli/output_path.hpp"
#include "core/forest/config.hpp"
#include "core/train/learning_curve.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"
#include "explain/input_names.hpp"
#include "explain/stats.hpp"
#include "render/importance_chart.hpp"
#include "render/line_chart.hpp"

namespace tpgx::cli {
namespace {

struct PlotCurvesOptions {
  std::vector<std::string> series;  // "LABEL=FILE.csv" or "FILE.csv"
  std::string output, title = "Learning curves";
  bool linear_x = false;
};

int run_plot_curves(const PlotCurvesOptions& o) {
  render::LineChart chart;
  chart.title = o.title;
  chart.x_label = "environment steps of training";
  chart.y_label = "accuracy (share of episodes reaching the goal)";
  chart.log_x = !o.linear_x;
  chart.y_percent = true;
  for (std::size_t i = 0; i < o.series.size(); ++i) {
    const std::string& arg = o.series[i];
    const std::size_t eq = arg.find('=');
    const std::string path = eq == std::string::npos ? arg : arg.substr(eq + 1);
    refuse_output_over_input(o.output, {path});
    const train::LearningCurve curve = train::read_learning_curve(path);
    render::ChartSeries s;
    s.label =
        eq == std::string::npos ? std::filesystem::path(path).stem().string() : arg.substr(0, eq);
    s.label += " (" + curve.algo + ", seeds " + curve.eval_seeds + ")";
    s.colour = render::series_colour(i);
    s.dashed = curve.algo == "tpg";
    for (const train::CurvePoint& p : curve.points)
      if (!chart.log_x || p.env_steps > 0) s.points.emplace_back(p.env_steps, p.accuracy);
    if (s.points.empty()) throw ConfigError(path + ": the learning curve has no point to draw");
    chart.series.push_back(std::move(s));
  }
  write_file_atomic(o.output, render::line_chart_svg(chart));
  std::cerr << "wrote " << o.output << "\n";
  return kOk;
}

struct PlotImportanceOptions {
  std::string stats, output, chart = "both", title;
  std::size_t rows = 12;
};

// The "importance" object of a stats document (docs/trace-format.md) as the chart's input.
render::ImportanceChartInput importance_from_stats(const std::string& path) {
  const nlohmann::json doc = load_json_file(path);
  const JsonReader r(doc, path);
  if (r["format"].string() != explain::kStatsFormatName)
    r["format"].fail(std::string("expected \"") + explain::kStatsFormatName + "\"");
  if (r["importance"].json().is_null())
    r["importance"].fail("the stats were collected with --no-importance; run stats without it");
  const forest::ForestConfig env =
      forest::forest_config_from_json(r["env"].json(), path + " (field 'env')");
  const JsonReader m = r["importance"];
  const JsonReader beams = m["beams"];
  const std::size_t n = beams.array_size(static_cast<std::size_t>(env.observation_size()));
  const explain::InputNames names =
      explain::lidar_input_names(static_cast<std::size_t>(env.n_lidar_beams), env.previous_scan,
                                 static_cast<std::size_t>(env.lidar_sector_minima));
  render::ImportanceChartInput in;
  // A rose shows one scan; more inputs (two scans, sector minima) are drawn as bars.
  in.polar = env.observation_size() == env.n_lidar_beams;
  in.decisions = m["decisions"].uint64();
  in.title = "Beam importance over " + std::to_string(in.decisions) + " decisions";
  for (std::size_t b = 0; b < n; ++b) {
    const JsonReader beam = beams.at(b);
    if (beam["beam"].uint64() != b) beam["beam"].fail("expected " + std::to_string(b));
    in.labels.push_back(names.label(b));
    in.mean_abs.push_back(beam["mean_abs_shapley"].number());
    in.top.push_back(beam["top_beam_decisions"].uint64());
    const JsonReader samples = beam["samples"];
    auto& out = in.samples.emplace_back();
    for (std::size_t k = 0; k < samples.array_size(); ++k) {
      const JsonReader sample = samples.at(k);
      sample.array_size(2);
      out.emplace_back(sample.at(0).number(), sample.at(1).number());
    }
  }
  return in;
}

int run_plot_importance(const PlotImportanceOptions& o) {
  render::ImportanceChartInput in = importance_from_stats(o.stats);
  if (!o.title.empty()) in.title = o.title;
  std::string svg;
  if (o.chart == "rose")
    svg = render::importance_rose_svg(in);
  else if (o.chart == "beeswarm")
    svg = render::importance_beeswarm_svg(in, o.rows);
  else
    svg = render::importance_svg(in);
  write_file_atomic(o.output, svg);
  std::cerr << "wrote " << o.output << "\n";
  return kOk;
}

void register_plot_commands(CLI::App& app, Registry& registry) {
  CLI::App* plot = command_family(app, "plot", "Charts as standalone SVG files");
  auto c = std::make_shared<PlotCurvesOptions>();
  CLI::App* curves = registry.add(
      *plot, "curves",
      "Learning curves (train --curve files): accuracy against environment steps, PPO solid, TPG "
      "dashed, on the same axes",
      [c] { return run_plot_curves(*c); });
  curves->add_option("SERIES", c->series, "learning curve CSV files, each as FILE or LABEL=FILE")
      ->required();
  curves->add_option("-o,--output", c->output, "SVG file to write")->required();
  curves->add_option("--title", c->title, "chart title");
  curves->add_flag("--linear-x", c->linear_x, "linear step axis (default: log10)");

  auto m = std::make_shared<PlotImportanceOptions>();
  CLI::App* importance = registry.add(
      *plot, "importance",
      "Global beam importance of a stats document (stats --json / -o): a polar rose of mean "
      "|Shapley| per beam and a beeswarm of each decision's contribution",
      [m] { return run_plot_importance(*m); });
  importance->add_option("STATS", m->stats, "stats JSON document (tpg-explain stats -o FILE)")
      ->required()
      ->check(CLI::ExistingFile);
  importance->add_option("-o,--output", m->output, "SVG file to write")->required();
  importance->add_option("--chart", m->chart, "rose, beeswarm or both (default)")
      ->check(CLI::IsMember({"rose", "beeswarm", "both"}));
  importance->add_option("--rows", m->rows, "beams in the beeswarm (default 12)");
  importance->add_option("--title", m->title, "chart title");
}

const CommandRegistrar kPlotCommands(65, register_plot_commands);

}  // namespace
}  // namespace tpgx::cli
