// `plot`: charts for docs and reports, as standalone SVG. `plot curves` draws learning curves
// (core/train/learning_curve.hpp files, PPO and TPG on the same axes).
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "cli/output_path.hpp"
#include "core/train/learning_curve.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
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
}

const CommandRegistrar kReg(65, register_plot_commands);

}  // namespace
}  // namespace tpgx::cli
