#pragma once
// GEGELATI 1.4.0 .dot agents: import, parsed with Graphviz's libcgraph (export is in
// gegelati_export.hpp). See docs/gegelati-compatibility.md.
#include <filesystem>
#include <string>

#include "core/tpg/agent.hpp"

namespace tpgx::tpg {

struct GegelatiImportOptions {
  int nb_registers = 16;      // the study's nbRegisters
  int nb_constants = 5;       // the study's nbProgramConstant
  int observation_size = 72;  // one data source of 72 doubles
};

// Reads a GEGELATI .dot file. Team index = T number, action vertices in order of first
// appearance of their label, roots = root teams in T order then root actions (GEGELATI's root
// order after import). Action labels are the ids as text (the caller may relabel them).
// Throws tpgx::ConfigError naming the file and the problem.
Agent import_gegelati_dot(const std::filesystem::path& path,
                          const GegelatiImportOptions& options = {});
Agent import_gegelati_dot_text(const std::string& text, const std::string& origin,
                               const GegelatiImportOptions& options = {});

}  // namespace tpgx::tpg
