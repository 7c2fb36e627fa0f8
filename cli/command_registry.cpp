#include <algorithm>
#include <utility>
#include <vector>

#include "cli/command.hpp"

namespace tpgx::cli {

namespace {
std::vector<std::pair<int, RegisterFn>>& registrars() {
  static std::vector<std::pair<int, RegisterFn>> list;  // built during static initialisation
  return list;
}
}  // namespace

CommandRegistrar::CommandRegistrar(int order, RegisterFn fn) {
  registrars().emplace_back(order, fn);
}

void register_all_commands(CLI::App& app, Registry& registry) {
  auto list = registrars();
  std::stable_sort(list.begin(), list.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [order, fn] : list) fn(app, registry);
}

}  // namespace tpgx::cli
