#include "core/util/cbor_file.hpp"

#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"

namespace tpgx {

namespace {
// Builds the document as from_cbor does, but stops at kMaxJsonDepth levels: CBOR's reader and
// everything that later walks the document recurse once per level.
class DepthBoundedBuilder {
 public:
  using json = nlohmann::json;
  explicit DepthBoundedBuilder(json& root) : dom_(root) {}

  bool null() { return dom_.null(); }
  bool boolean(bool v) { return dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const json::string_t& s) {
    return dom_.number_float(v, s);
  }
  bool string(json::string_t& v) { return dom_.string(v); }
  bool binary(json::binary_t& v) { return dom_.binary(v); }
  bool start_object(std::size_t n) { return enter() && dom_.start_object(n); }
  bool key(json::string_t& v) { return dom_.key(v); }
  bool end_object() { return leave() && dom_.end_object(); }
  bool start_array(std::size_t n) { return enter() && dom_.start_array(n); }
  bool end_array() { return leave() && dom_.end_array(); }
  bool parse_error(std::size_t position, const std::string& token,
                   const nlohmann::detail::exception& e) {
    return dom_.parse_error(position, token, e);
  }

  bool too_deep() const { return too_deep_; }

 private:
  bool enter() {
    if (++depth_ <= kMaxJsonDepth) return true;
    too_deep_ = true;
    return false;
  }
  bool leave() {
    --depth_;
    return true;
  }
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  int depth_ = 0;
  bool too_deep_ = false;
};
}  // namespace

void write_cbor_atomic(const std::filesystem::path& path, const nlohmann::json& document) {
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(document);
  write_file_atomic(path,
                    std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

nlohmann::json read_cbor_file(const std::filesystem::path& path, const std::string& what) {
  nlohmann::json document;
  DepthBoundedBuilder builder(document);
  try {
    nlohmann::json::sax_parse(read_file(path), &builder, nlohmann::json::input_format_t::cbor);
  } catch (const std::exception& e) {
    throw ConfigError(path.string() + ": not a readable " + what + ": " + e.what());
  }
  if (builder.too_deep())
    throw ConfigError(path.string() + ": not a readable " + what + ": nested deeper than " +
                      std::to_string(kMaxJsonDepth) + " levels");
  return document;
}

}  // namespace tpgx
