// Writes the agents of the browser test into DIR: cautious.json (a long episode, no fixture
// needed) and hostile.json (provenance and action labels made of markup that must stay text).
#include <filesystem>
#include <iostream>
#include <string>

#include "core/tpg/agent_file.hpp"
#include "testkit/synthetic_agent.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: webview_test_agents DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  tpgx::tpg::save_agent(tpgx::testkit::make_cautious_agent(), dir / "cautious.json");

  const std::string hostile = "</script><img src=x onerror=alert(1)>";
  tpgx::tpg::Agent agent = tpgx::testkit::make_random_agent(7);
  agent.provenance = {{"source", hostile}, {"notes", {hostile, "a & b <!-- c -->"}}};
  for (auto& action : agent.actions) action.label = hostile + " " + std::to_string(action.id);
  tpgx::tpg::save_agent(agent, dir / "hostile.json");
  std::cout << "wrote " << (dir / "cautious.json") << " and " << (dir / "hostile.json") << "\n";
  return 0;
}
