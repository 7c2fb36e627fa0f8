#pragma once
// The trace file: a versioned JSON document (docs/trace-format.md). Writing is deterministic and
// atomic; reading checks every field and names the first wrong one (tpgx::ConfigError).
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "explain/trace.hpp"

namespace tpgx::explain {

inline constexpr const char* kTraceFormatName = "tpg-explain-trace";
// Version 2 is written; versions 1 and 2 are read (docs/trace-format.md).
inline constexpr int kTraceFormatVersion = 2;

// The document (keys in schema order).
nlohmann::ordered_json trace_to_json(const EpisodeTrace& trace);
// The file text: the document with one step per line (compact, and diffable step by step).
std::string trace_file_text(const EpisodeTrace& trace);
void save_trace(const EpisodeTrace& trace, const std::filesystem::path& path);

// Parses a document; `origin` names it in errors.
EpisodeTrace trace_from_json(const nlohmann::json& doc, const std::string& origin);
EpisodeTrace load_trace(const std::filesystem::path& path);

// "running", "collision", "goal", "truncation" -> the outcome; false when unknown.
bool outcome_from_name(const std::string& name, forest::Outcome& outcome);

}  // namespace tpgx::explain
