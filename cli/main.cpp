// tpg-explain: train Tangled Program Graph agents on the drone forest and show why they act.
#include <iostream>

#include "cli/command.hpp"
#include "core/util/json_config.hpp"
#include "core/util/memory_policy.hpp"

int main(int argc, char** argv) {
  using namespace tpgx::cli;
  tpgx::keep_freed_memory();
  CLI::App app{"tpg-explain: train TPG agents for the drone forest and explain every decision"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(TPGX_VERSION));
  Registry registry;
  register_forest_commands(app, registry);
  register_bench_commands(app, registry);
  register_all_commands(app, registry);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kBadInput;
  }
  // The chosen leaf subcommand (nested ones such as "bench sim" included).
  // (An index loop: clang 14 cannot compile libstdc++ 12's views::reverse.)
  for (std::size_t i = registry.entries.size(); i-- > 0;) {
    const auto& entry = registry.entries[i];
    if (!entry.app->parsed()) continue;
    try {
      return entry.run();
    } catch (const tpgx::ConfigError& e) {
      std::cerr << "error: " << e.what() << "\n";
      return kBadInput;
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return kInternal;
    }
  }
  std::cerr << app.help();
  return kBadInput;
}
