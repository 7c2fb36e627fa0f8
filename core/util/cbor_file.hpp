#pragma once
// Binary JSON (CBOR) files, for checkpoints: exact doubles (NaN and infinities included), compact,
// written atomically. Errors name the file.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace tpgx {

void write_cbor_atomic(const std::filesystem::path& path, const nlohmann::json& document);
// Throws tpgx::ConfigError "PATH: not a readable WHAT: reason".
nlohmann::json read_cbor_file(const std::filesystem::path& path, const std::string& what);

}  // namespace tpgx
