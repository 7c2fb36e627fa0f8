#pragma once
// JSON helpers shared by the trace, stats and why documents: doubles that round-trip bit for bit
// (non-finite values as the strings "nan", "inf", "-inf", since JSON has no such numbers; the
// reader, tpgx::JsonReader in core/util/json_reader.hpp, reads them back) and the documents'
// common first keys.
#include <nlohmann/json.hpp>

#include <cmath>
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

}  // namespace tpgx::explain
