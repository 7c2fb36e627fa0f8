#pragma once
// Export to GEGELATI 1.4.0's .dot layout (the exact lines its line-based importer reads), and
// only what GEGELATI runs with this engine's decisions: a file is written exactly, or, in lossy
// mode, with each change counted. See docs/gegelati-compatibility.md.
#include <string>

#include "core/tpg/agent.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::tpg {

// Why an agent cannot be carried to GEGELATI exactly (a bad-input error: exit status 2).
class GegelatiExportError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

struct GegelatiExportOptions {
  // Write the file even when it cannot decide as the agent does: constants rounded to int32,
  // effective operands that read a constant read a register instead. Never a file that makes
  // GEGELATI read a constant through a double instruction (a division by zero there).
  bool lossy = false;
};

// What the export changed in the programs (all exact unless lossy says otherwise).
struct GegelatiExportChanges {
  int intron_constant_reads = 0;     // exact: intron operands that read a constant, made registers
  int locations_reduced = 0;         // exact: locations beyond GEGELATI's largest address space,
                                     //   taken modulo their source's size (as the engine does)
  int constants_rounded = 0;         // lossy: constants that were not 32-bit integers
  int effective_constant_reads = 0;  // lossy: effective operands that read a constant
  bool exact() const { return constants_rounded == 0 && effective_constant_reads == 0; }
};

struct GegelatiExport {
  std::string text;
  GegelatiExportChanges changes;
};

// The .dot text. Without `lossy`, throws GegelatiExportError naming the first program and line
// that GEGELATI 1.4.0 cannot run as this engine does. Throws GegelatiExportError too for an
// instruction set other than the study's. The file is checked by importing it back: every edge
// must lead where it led and run the same effective lines (std::logic_error otherwise, a bug).
GegelatiExport export_gegelati_dot(const Agent& agent, const GegelatiExportOptions& options = {});

}  // namespace tpgx::tpg
