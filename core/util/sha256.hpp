#pragma once
// Content hashes of saved agents and traces (OpenSSL's SHA-256: a well-kept implementation).
#include <string>
#include <string_view>

namespace tpgx {
// Lower-case hex SHA-256 of `data`.
std::string sha256_hex(std::string_view data);
}  // namespace tpgx
