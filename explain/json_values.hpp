#pragma once
// JSON helpers shared by the trace, stats and why documents: doubles that round-trip bit for bit
// (non-finite values as the strings "nan", "inf", "-inf", since JSON has no such numbers), and a
// reader that names the field path of every error ("steps[3].path[0].winner").
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <string>

namespace tpgx::explain {

// A finite double as a JSON number (nlohmann prints the shortest text that reads back exactly);
// NaN, +inf and -inf as "nan", "inf" and "-inf".
template <class Json = nlohmann::json>
Json json_double(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return value;
}

// The first keys of every explain document (trace, stats, why): format, version, agent_hash.
nlohmann::ordered_json document_header(const char* format, int version,
                                       const std::string& agent_hash);
// A UAV state {time, x, y, vx, vy} (why's "state", the trace's "final").
nlohmann::ordered_json uav_state_json(double time, double x, double y, double vx, double vy);

// Reads one field of a JSON document; every error throws tpgx::ConfigError reading
// "ORIGIN: field 'PATH': reason".
class JsonReader {
 public:
  JsonReader(const nlohmann::json& value, const std::string& origin, std::string path = "");

  // A required key of an object.
  JsonReader operator[](const char* key) const;
  bool has(const char* key) const;
  // An element of an array (checked).
  JsonReader at(std::size_t index) const;
  // The size of an array; `expected` (when not SIZE_MAX) must match.
  std::size_t array_size(std::size_t expected = SIZE_MAX) const;
  // Rejects keys of an object outside `allowed` (a nullptr-terminated list).
  void allow_only(const char* const* allowed) const;

  double number() const;  // a JSON number or "nan" / "inf" / "-inf"
  std::int64_t integer(std::int64_t min, std::int64_t max) const;
  std::uint64_t uint64() const;
  std::string string() const;

  const nlohmann::json& json() const { return value_; }
  const std::string& origin() const { return origin_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& reason) const;

 private:
  const nlohmann::json& value_;
  const std::string& origin_;
  std::string path_;
};

}  // namespace tpgx::explain
