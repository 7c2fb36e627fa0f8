#include "core/util/cbor_file.hpp"

#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"

namespace tpgx {

void write_cbor_atomic(const std::filesystem::path& path, const nlohmann::json& document) {
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(document);
  write_file_atomic(path,
                    std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

nlohmann::json read_cbor_file(const std::filesystem::path& path, const std::string& what) {
  try {
    return nlohmann::json::from_cbor(read_file(path));
  } catch (const std::exception& e) {
    throw ConfigError(path.string() + ": not a readable " + what + ": " + e.what());
  }
}

}  // namespace tpgx
