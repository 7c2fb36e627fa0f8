#pragma once
// Loading an agent for the drone forest from either file kind users hold: a tpg-explain agent
// (.json) or a GEGELATI .dot file. Here, in the layer that joins the forest and the engine,
// because a .dot agent's actions are labelled with the forest's labels; the CLI and the Python
// module both load agents through it.
#include <filesystem>

#include "core/tpg/agent.hpp"

namespace tpgx::train {

// .dot files are imported (study's instruction set, 16 registers, 5 constants, 72 beams) and their
// actions labelled with the drone forest's labels; anything else is read as an agent JSON file.
// Throws tpgx::ConfigError naming the file and the problem.
tpg::Agent load_forest_agent(const std::filesystem::path& path);

// The GEGELATI .dot import alone, actions labelled as above.
tpg::Agent import_gegelati_forest_agent(const std::filesystem::path& path);

}  // namespace tpgx::train
