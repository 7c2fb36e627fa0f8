#include "core/util/json_reader.hpp"

#include <limits>

#include "core/util/json_config.hpp"

namespace tpgx {

namespace {
// A type error quotes the value, cut short: a damaged array must not fill the terminal.
constexpr std::size_t kMaxQuoted = 80;
}  // namespace

JsonReader::JsonReader(const nlohmann::json& value, const std::string& origin, std::string path)
    : value_(value), origin_(origin), path_(std::move(path)) {}

void JsonReader::fail(const std::string& reason) const {
  throw ConfigError(origin_ + ": field '" + (path_.empty() ? std::string("(document)") : path_) +
                    "': " + reason);
}

std::string JsonReader::got() const {
  std::string text = value_.dump();
  if (text.size() > kMaxQuoted) text = text.substr(0, kMaxQuoted) + "...";
  return ", got " + text;
}

JsonReader JsonReader::operator[](const char* key) const {
  if (!value_.is_object()) fail("expected an object");
  const std::string child = path_.empty() ? std::string(key) : path_ + "." + key;
  const auto it = value_.find(key);
  if (it == value_.end()) JsonReader(value_, origin_, child).fail("missing");
  return JsonReader(*it, origin_, child);
}

bool JsonReader::has(const char* key) const { return value_.is_object() && value_.contains(key); }

JsonReader JsonReader::at(std::size_t index) const {
  const std::string child = path_ + "[" + std::to_string(index) + "]";
  if (!value_.is_array()) fail("expected an array");
  if (index >= value_.size()) JsonReader(value_, origin_, child).fail("missing");
  return JsonReader(value_[index], origin_, child);
}

std::size_t JsonReader::array_size(std::size_t expected) const {
  if (!value_.is_array()) fail("expected an array");
  if (expected != SIZE_MAX && value_.size() != expected)
    fail("expected " + std::to_string(expected) + " elements, found " +
         std::to_string(value_.size()));
  return value_.size();
}

void JsonReader::expect_object() const {
  if (!value_.is_object()) fail("expected an object");
}

void JsonReader::allow_only(const char* const* allowed) const {
  expect_object();
  for (const auto& item : value_.items()) {
    bool known = false;
    for (const char* const* a = allowed; *a && !known; ++a) known = item.key() == *a;
    if (!known)
      JsonReader(item.value(), origin_, path_.empty() ? item.key() : path_ + "." + item.key())
          .fail("unknown key");
  }
}

double JsonReader::number() const {
  if (value_.is_number()) return value_.get<double>();
  if (value_.is_string()) {
    const auto& s = value_.get_ref<const std::string&>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  fail("expected a number (or \"nan\", \"inf\", \"-inf\")");
}

double JsonReader::real() const {
  if (!value_.is_number()) fail("expected a number" + got());
  return value_.get<double>();
}

std::int64_t JsonReader::integer(std::int64_t min, std::int64_t max) const {
  std::int64_t v = 0;
  if (value_.is_number_unsigned()) {
    // Compared as written: an unsigned value above INT64_MAX would read as a negative one.
    const auto u = value_.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      fail("must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], found " +
           std::to_string(u));
    v = static_cast<std::int64_t>(u);
  } else if (value_.is_number_integer()) {
    v = value_.get<std::int64_t>();
  } else {
    fail("expected an integer" + got());
  }
  if (v < min || v > max)
    fail("must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], found " +
         std::to_string(v));
  return v;
}

std::uint64_t JsonReader::uint64() const {
  if (value_.is_number_unsigned()) return value_.get<std::uint64_t>();
  if (value_.is_number_integer() && value_.get<std::int64_t>() >= 0)
    return static_cast<std::uint64_t>(value_.get<std::int64_t>());
  fail("expected a non-negative integer" + got());
}

bool JsonReader::boolean() const {
  if (!value_.is_boolean()) fail("expected true or false" + got());
  return value_.get<bool>();
}

std::string JsonReader::string() const {
  if (!value_.is_string()) fail("expected a string" + got());
  return value_.get<std::string>();
}

}  // namespace tpgx
