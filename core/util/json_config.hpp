#pragma once
// Reading configuration structs from JSON: every field has a default, a type check and a range
// check, unknown keys are errors, and every error names the file and the dotted field path.
// Documents without defaults (agents, traces, models, checkpoints) read through JsonReader
// (json_reader.hpp) instead; both give the message "FILE: field 'a.b': reason".
#include <nlohmann/json.hpp>

#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace tpgx {

// A configuration or input file is wrong. what() reads "FILE: field 'a.b': reason".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The deepest nesting a loader accepts (JSON and CBOR): an agent needs 4 levels, a trace 5.
inline constexpr int kMaxJsonDepth = 256;

// Parses a JSON file (comments allowed, as in GEGELATI's params.json). Throws ConfigError.
nlohmann::json load_json_file(const std::filesystem::path& path);
// Parses JSON text; `origin` names it in errors. Throws ConfigError (also when nested deeper
// than kMaxJsonDepth).
nlohmann::json parse_json_text(const std::string& text, const std::string& origin);

// Walks one JSON object, reading fields into a struct, then reports keys that were never read.
class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string origin, std::string prefix = "");

  // Each reader leaves `out` unchanged (its default) when the key is absent.
  void read(const char* key, double& out, double min, double max);
  void read(const char* key, int& out, int min, int max);
  void read(const char* key, std::uint64_t& out);
  void read(const char* key, bool& out);
  void read(const char* key, std::string& out);
  // An array of [min_size, max_size] integers, each in [min, max].
  void read(const char* key, std::vector<int>& out, std::size_t min_size, std::size_t max_size,
            int min, int max);
  // An array of [min_size, max_size] strings.
  void read(const char* key, std::vector<std::string>& out, std::size_t min_size,
            std::size_t max_size);
  // A nested object; returns a reader for it (or for an empty object when absent).
  JsonFields object(const char* key);
  bool has(const char* key) const;
  // Throws ConfigError for the first key that no read() asked for.
  void reject_unknown() const;

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  const std::string& origin() const { return origin_; }

 private:
  const nlohmann::json* find(const char* key);
  int integer_in(const nlohmann::json& v, const std::string& key, int min, int max) const;
  nlohmann::json object_;
  std::string origin_;
  std::string prefix_;
  std::set<std::string> seen_;
};

}  // namespace tpgx
