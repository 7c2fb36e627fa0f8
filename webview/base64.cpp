#include "webview/base64.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <climits>
#include <stdexcept>

namespace tpgx::webview {

std::string base64_encode(const void* data, std::size_t size) {
  std::string out;
  const auto* bytes = static_cast<const unsigned char*>(data);
  // EVP_EncodeBlock takes an int length: encode in chunks of a multiple of 3 bytes.
  constexpr std::size_t kChunk = 3 * (1u << 20);
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t at = 0; at < size; at += kChunk) {
    const std::size_t n = std::min(kChunk, size - at);
    std::string block((n + 2) / 3 * 4 + 1, '\0');
    const int written = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(block.data()), bytes + at,
                                        static_cast<int>(n));
    if (written < 0) throw std::runtime_error("base64 encoding failed");
    out.append(block.data(), static_cast<std::size_t>(written));
  }
  return out;
}

std::string base64_decode(const std::string& text) {
  if (text.size() % 4 != 0)
    throw std::invalid_argument("base64 text of a length not a multiple of 4");
  std::string out;
  constexpr std::size_t kChunk = 4 * (1u << 20);
  for (std::size_t at = 0; at < text.size(); at += kChunk) {
    const std::size_t n = std::min(kChunk, text.size() - at);
    std::string block(n / 4 * 3, '\0');
    const int written = EVP_DecodeBlock(reinterpret_cast<unsigned char*>(block.data()),
                                        reinterpret_cast<const unsigned char*>(text.data() + at),
                                        static_cast<int>(n));
    if (written < 0) throw std::invalid_argument("malformed base64 text");
    block.resize(static_cast<std::size_t>(written));
    out += block;
  }
  // EVP_DecodeBlock keeps the padding's zero bytes: drop one per '='.
  std::size_t padding = 0;
  for (std::size_t i = text.size(); i > 0 && text[i - 1] == '='; --i) ++padding;
  out.resize(out.size() - std::min(padding, out.size()));
  return out;
}

}  // namespace tpgx::webview
