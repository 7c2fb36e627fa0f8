#pragma once
// The versioned JSON agent file (schema: docs/agent-format.md). Saving is atomic; loading checks
// every field and every invariant and reports what is wrong, never crashes.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/tpg/agent.hpp"

namespace tpgx {
class JsonReader;
}

namespace tpgx::tpg {

inline constexpr int kAgentFormatVersion = 1;
inline constexpr const char* kAgentFormatName = "tpg-explain-agent";

// The JSON document of an agent, with its content hash.
nlohmann::json agent_to_json(const Agent& agent);
// Parses and validates; `origin` names the file in errors (tpgx::ConfigError).
Agent agent_from_json(const nlohmann::json& doc, const std::string& origin);
// The same for an agent inside another document (a checkpoint's population): errors name the
// full field path ("population.graph.nb_registers").
Agent agent_from_json(const JsonReader& in);

// SHA-256 over the canonical JSON of the graph and provenance (what content_hash holds).
std::string agent_hash(const Agent& agent);

// Writes atomically (temporary file + rename). The text is deterministic for a given agent.
void save_agent(const Agent& agent, const std::filesystem::path& path);
std::string agent_file_text(const Agent& agent);
// Throws tpgx::ConfigError naming the file and the problem.
Agent load_agent(const std::filesystem::path& path);

}  // namespace tpgx::tpg
