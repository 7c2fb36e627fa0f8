#pragma once
// How a subcommand plugs into tpg-explain: each cmd_*.cpp file defines one register function
// that adds its CLI11 subcommand(s) and the function to run when chosen. main.cpp lists them.
#include <CLI/CLI.hpp>

#include "cli/exit_status.hpp"

#include <algorithm>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace tpgx::cli {

// The worker threads for a --threads value: `requested` when positive, else every core.
inline int worker_threads(int requested) {
  return requested > 0 ? requested
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}


struct Registry {
  struct Entry {
    CLI::App* app;
    std::function<int()> run;
  };
  std::vector<Entry> entries;
  // Adds a subcommand of `parent`; `run` is called when it is the one chosen.
  CLI::App* add(CLI::App& parent, const std::string& name, const std::string& help,
                std::function<int()> run) {
    CLI::App* sub = parent.add_subcommand(name, help);
    entries.push_back({sub, std::move(run)});
    return sub;
  }
  // Binds the function of an already created subcommand (for late-bound option storage).
  void bind(CLI::App* app, std::function<int()> run) {
    for (auto& e : entries)
      if (e.app == app) {
        e.run = std::move(run);
        return;
      }
  }
};

// The parent of a command family shared by several files (e.g. "plot"): the first caller creates
// it, later ones add their subcommands to the same one.
inline CLI::App* command_family(CLI::App& app, const std::string& name, const std::string& help) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() == name) return sub;
  CLI::App* family = app.add_subcommand(name, help);
  family->require_subcommand(1);
  return family;
}

// A command family registers itself from its own cmd_*.cpp file, so adding a command touches
// only that file:  const CommandRegistrar kTraceCommands(40, register_trace_commands);
// `order` fixes the order of commands in --help. The registrar and the file's helpers need names
// of their own: the unity build (cmake/unity.cmake) compiles several cmd_*.cpp files as one.
using RegisterFn = void (*)(CLI::App&, Registry&);
struct CommandRegistrar {
  CommandRegistrar(int order, RegisterFn fn);
};
// Calls every registered function in order.
void register_all_commands(CLI::App& app, Registry& registry);

// Families registered explicitly by main.cpp (the first ones, which come first in --help).
void register_forest_commands(CLI::App& app, Registry& registry);
void register_bench_commands(CLI::App& app, Registry& registry);

}  // namespace tpgx::cli
