#pragma once
// PNG files through libpng: 8-bit RGB (the pictures are opaque), no timestamp or other varying
// chunk, so the same image always gives the same bytes. Decoding is here too, for checks.
#include <filesystem>
#include <string>
#include <string_view>

#include "render/raster_backend.hpp"

namespace tpgx::render {

struct PngOptions {
  int compression = 6;  // zlib level 0..9
  // No row filters and zlib's run-length strategy: several times faster on these flat-coloured
  // pictures, files about twice as large (animation frames).
  bool fast = false;
};
inline constexpr PngOptions kFastPng{1, true};

// The PNG bytes of `image`. Throws std::runtime_error when libpng fails.
std::string encode_png(const Image& image, const PngOptions& options = {});
// encode_png written atomically to `path`.
void write_png(const std::filesystem::path& path, const Image& image,
               const PngOptions& options = {});
// Decodes any 8-bit PNG to RGBA. Throws std::runtime_error naming `origin` when it is not one.
Image decode_png(std::string_view bytes, const std::string& origin);

}  // namespace tpgx::render
