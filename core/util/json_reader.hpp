#pragma once
// Reading JSON documents (agents, traces, statistics, models, checkpoints): every value is
// required unless the loader asks has(), every type and range is checked, and every error throws
// tpgx::ConfigError reading "ORIGIN: field 'PATH': reason", PATH the full dotted path
// ("population.graph.programs[3].lines[0][2]"). Configs with defaults read through JsonFields
// (json_config.hpp) instead; both give the same message shape.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace tpgx {

class JsonReader {
 public:
  // Holds references: `value` and `origin` must outlive the reader and every reader made from it.
  JsonReader(const nlohmann::json& value, const std::string& origin, std::string path = "");

  // A required key of an object.
  JsonReader operator[](const char* key) const;
  bool has(const char* key) const;
  // An element of an array (checked).
  JsonReader at(std::size_t index) const;
  // The size of an array; `expected` (when not SIZE_MAX) must match.
  std::size_t array_size(std::size_t expected = SIZE_MAX) const;
  // Throws unless the value is an object.
  void expect_object() const;
  // Rejects keys of an object outside `allowed` (a nullptr-terminated list).
  void allow_only(const char* const* allowed) const;

  double number() const;  // a JSON number or "nan" / "inf" / "-inf"
  double real() const;    // a JSON number only (CBOR may hold NaN or infinities)
  std::int64_t integer(std::int64_t min, std::int64_t max) const;
  std::uint64_t uint64() const;
  bool boolean() const;
  std::string string() const;

  const nlohmann::json& json() const { return value_; }
  const std::string& origin() const { return origin_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& reason) const;
  // ", got VALUE" (cut short) for a loader's own messages about this value.
  std::string got() const;

 private:
  const nlohmann::json& value_;
  const std::string& origin_;
  std::string path_;
};

}  // namespace tpgx
