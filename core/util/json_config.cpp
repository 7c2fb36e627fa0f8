#include "core/util/json_config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace tpgx {

nlohmann::json parse_json_text(const std::string& text, const std::string& origin) {
  // Writing, hashing and comparing a document recurse once per level: bound the depth here,
  // before anything else sees it (the parser itself is iterative).
  const auto bound_depth = [&origin](int depth, nlohmann::json::parse_event_t event,
                                     nlohmann::json&) {
    if (depth >= kMaxJsonDepth && (event == nlohmann::json::parse_event_t::object_start ||
                                   event == nlohmann::json::parse_event_t::array_start))
      throw ConfigError(origin + ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                        " levels (no file of ours needs more)");
    return true;
  };
  try {
    return nlohmann::json::parse(text, bound_depth, /*allow_exceptions=*/true,
                                 /*ignore_comments=*/true);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw ConfigError(origin + ": not valid JSON: " + e.what());
  }
}

nlohmann::json load_json_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_json_text(s.str(), path.string());
}

JsonFields::JsonFields(const nlohmann::json& object, std::string origin, std::string prefix)
    : object_(object), origin_(std::move(origin)), prefix_(std::move(prefix)) {
  if (!object_.is_object()) {
    throw ConfigError(origin_ + ": " +
                      (prefix_.empty() ? std::string("top level") : "field '" + prefix_ + "'") +
                      ": expected a JSON object");
  }
}

void JsonFields::fail(const std::string& key, const std::string& reason) const {
  throw ConfigError(origin_ + ": field '" + prefix_ + key + "': " + reason);
}

const nlohmann::json* JsonFields::find(const char* key) {
  seen_.insert(key);
  auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

bool JsonFields::has(const char* key) const { return object_.contains(key); }

void JsonFields::read(const char* key, double& out, double min, double max) {
  const nlohmann::json* v = find(key);
  if (!v) return;
  if (!v->is_number()) fail(key, "expected a number, got " + v->dump());
  const double x = v->get<double>();
  if (!std::isfinite(x) || x < min || x > max) {
    std::ostringstream s;
    s << "value " << x << " is outside [" << min << ", " << max << "]";
    fail(key, s.str());
  }
  out = x;
}

int JsonFields::integer_in(const nlohmann::json& v, const std::string& key, int min,
                           int max) const {
  if (!v.is_number_integer()) fail(key, "expected an integer, got " + v.dump());
  // An unsigned value above INT64_MAX would read as a negative one: report it as written.
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(max)) {
    fail(key, "value " + std::to_string(v.get<std::uint64_t>()) + " is outside [" +
                  std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  const long long x = v.get<long long>();
  if (x < min || x > max) {
    fail(key, "value " + std::to_string(x) + " is outside [" + std::to_string(min) + ", " +
                  std::to_string(max) + "]");
  }
  return static_cast<int>(x);
}

void JsonFields::read(const char* key, int& out, int min, int max) {
  const nlohmann::json* v = find(key);
  if (!v) return;
  out = integer_in(*v, key, min, max);
}

void JsonFields::read(const char* key, std::vector<int>& out, std::size_t min_size,
                      std::size_t max_size, int min, int max) {
  const nlohmann::json* v = find(key);
  if (!v) return;
  if (!v->is_array() || v->size() < min_size || v->size() > max_size)
    fail(key, "expected an array of " + std::to_string(min_size) + " to " +
                  std::to_string(max_size) + " integers, got " + v->dump());
  std::vector<int> values;
  for (std::size_t i = 0; i < v->size(); ++i)
    values.push_back(
        integer_in((*v)[i], std::string(key) + "[" + std::to_string(i) + "]", min, max));
  out = std::move(values);
}

void JsonFields::read(const char* key, std::vector<std::string>& out, std::size_t min_size,
                      std::size_t max_size) {
  const nlohmann::json* v = find(key);
  if (!v) return;
  if (!v->is_array() || v->size() < min_size || v->size() > max_size)
    fail(key, "expected an array of " + std::to_string(min_size) + " to " +
                  std::to_string(max_size) + " strings, got " + v->dump());
  std::vector<std::string> values;
  for (std::size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_string())
      fail(std::string(key) + "[" + std::to_string(i) + "]",
           "expected a string, got " + (*v)[i].dump());
    values.push_back((*v)[i].get<std::string>());
  }
  out = std::move(values);
}

void JsonFields::read(const char* key, std::uint64_t& out) {
  const nlohmann::json* v = find(key);
  if (!v) return;
  if (!v->is_number_unsigned()) fail(key, "expected a non-negative integer, got " + v->dump());
  out = v->get<std::uint64_t>();
}

void JsonFields::read(const char* key, bool& out) {
  const nlohmann::json* v = find(key);
  if (!v) return;
  if (!v->is_boolean()) fail(key, "expected true or false, got " + v->dump());
  out = v->get<bool>();
}

void JsonFields::read(const char* key, std::string& out) {
  const nlohmann::json* v = find(key);
  if (!v) return;
  if (!v->is_string()) fail(key, "expected a string, got " + v->dump());
  out = v->get<std::string>();
}

JsonFields JsonFields::object(const char* key) {
  const nlohmann::json* v = find(key);
  if (!v) return JsonFields(nlohmann::json::object(), origin_, prefix_ + key + ".");
  if (!v->is_object()) fail(key, "expected a JSON object, got " + v->dump());
  return JsonFields(*v, origin_, prefix_ + key + ".");
}

void JsonFields::reject_unknown() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    // The study's env_config.json documents fields with "//name" keys: those are comments.
    if (it.key().rfind("//", 0) == 0) continue;
    if (!seen_.count(it.key())) fail(it.key(), "unknown key");
  }
}

}  // namespace tpgx
