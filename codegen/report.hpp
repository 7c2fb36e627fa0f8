#pragma once
// What `codegen` tells its user: what was written, what the exact tier of prune removes (or
// removed), the worst case of one decision, the Cortex-M4 sizes and the verification.
// JSON schema: docs/codegen.md ("tpg-explain-codegen-report", version 1).
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "codegen/c_library.hpp"
#include "codegen/cost.hpp"
#include "codegen/prepare.hpp"
#include "codegen/toolchain.hpp"
#include "codegen/verify.hpp"

namespace tpgx::codegen {

struct CodegenReport {
  std::string source_agent_hash;  // the user's agent
  const PreparedAgent* prepared = nullptr;
  const GeneratedLibrary* library = nullptr;
  WorstCase worst;
  std::optional<CortexM4Build> cortex_m4;  // empty: the compiler is absent
  std::string cortex_m4_compiler;
  std::optional<Verification> verification;
  std::string verified_on;  // "observations.csv (500 rows)", "episodes 0..99 of ENV"
};

nlohmann::ordered_json codegen_report_json(const CodegenReport& report);
std::string codegen_report_text(const CodegenReport& report);

}  // namespace tpgx::codegen
