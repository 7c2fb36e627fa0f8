// `tpg-explain forest`: the forest a config and a seed generate, as a table or as JSON.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "core/forest/config.hpp"
#include "core/forest/forest.hpp"

namespace tpgx::cli {
namespace {

struct ForestOptions {
  std::string env;
  std::uint64_t seed = 0;
  bool json = false;
};

// Ordered so that a reader sees version and seed first and every tree as x, y, r, vx.
nlohmann::ordered_json forest_json(const forest::ForestConfig& config, std::uint64_t seed,
                                   const std::vector<forest::Tree>& trees) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const forest::Tree& t : trees)
    list.push_back({{"x", t.x}, {"y", t.y}, {"r", t.r}, {"vx", t.vx}});
  return {{"version", 1},
          {"seed", seed},
          {"env", forest::forest_config_to_json(config)},
          {"trees", std::move(list)}};
}

void print_table(const ForestOptions& o, const forest::ForestConfig& config,
                 const std::vector<forest::Tree>& trees) {
  std::cout << "forest of seed " << o.seed << " from " << o.env << " ("
            << (config.is_dynamic() ? "dynamic" : "static") << ")\n";
  std::printf("%5s %10s %10s %8s %8s\n", "#", "x", "y", "r", "vx");
  std::size_t moving = 0;
  for (std::size_t i = 0; i < trees.size(); ++i) {
    const forest::Tree& t = trees[i];
    std::printf("%5zu %10.4f %10.4f %8.4f %8.4f\n", i, t.x, t.y, t.r, t.vx);
    moving += t.vx != 0;
  }
  std::printf("trees: %zu (%zu static, %zu moving)\n", trees.size(), trees.size() - moving, moving);
}

int run_forest(const ForestOptions& o) {
  const forest::ForestConfig config = forest::load_forest_config(o.env);  // throws before output
  const auto trees = forest::generate_forest(config, o.seed);
  if (o.json) {
    std::cout << forest_json(config, o.seed, trees).dump(2) << "\n";
  } else {
    std::cout << std::flush;  // printf and cout share stdout: keep their order
    print_table(o, config, trees);
  }
  return kOk;
}

}  // namespace

void register_forest_commands(CLI::App& app, Registry& registry) {
  auto o = std::make_shared<ForestOptions>();
  CLI::App* cmd = registry.add(app, "forest", "Print the forest an env config generates for a seed",
                               [o] { return run_forest(*o); });
  cmd->add_option("--env", o->env, "Env config file (JSON, docs/env-config-format.md)")->required();
  cmd->add_option("--seed", o->seed, "Forest seed")->check(integer_in(0))->required();
  cmd->add_flag("--json", o->json, "Print JSON {version, seed, env, trees} instead of a table");
}

}  // namespace tpgx::cli
