#pragma once
// Base64 (RFC 4648, with padding) through OpenSSL libcrypto: how the HTML report carries long
// arrays of exact doubles compactly (8 bytes each in 10.7 characters, against up to 24 as decimal
// text).
#include <cstddef>
#include <string>

namespace tpgx::webview {

std::string base64_encode(const void* data, std::size_t size);
// The bytes of base64 text (with padding). Throws std::invalid_argument on malformed text.
std::string base64_decode(const std::string& text);

}  // namespace tpgx::webview
