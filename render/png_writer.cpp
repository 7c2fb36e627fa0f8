#include "render/png_writer.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/util/atomic_file.hpp"

namespace tpgx::render {
namespace {

// libpng reports errors by longjmp; these functions keep only trivially destructible locals
// alive across setjmp, so nothing is skipped when it jumps.

// libpng's errors end in a longjmp back to the caller's setjmp; the message is kept for the
// exception instead of being printed.
struct PngError {
  char message[128] = "";
};
void on_error(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof error->message, "%s", message);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))
      ->append(reinterpret_cast<const char*>(data), length);
}
void png_flush_nothing(png_structp) {}

// Writes RGB rows from `rgba`; returns false when libpng failed.
bool encode_rows(const Image& image, const PngOptions& options, png_bytep row, std::string* out,
                 PngError* error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, error, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, append_bytes, png_flush_nothing);
  png_set_compression_level(png, options.compression);
  if (options.fast) {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_set_compression_strategy(png, Z_RLE);
  }
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::uint8_t* pixels = image.rgba.data();
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* src = pixels + static_cast<std::size_t>(y) * image.width * 4;
    for (int x = 0; x < image.width; ++x) std::memcpy(row + 3 * x, src + 4 * x, 3);
    png_write_row(png, row);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

struct ReadCursor {
  const char* data;
  std::size_t left;
};
void read_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* cursor = static_cast<ReadCursor*>(png_get_io_ptr(png));
  if (length > cursor->left) png_error(png, "truncated");
  std::memcpy(data, cursor->data, length);
  cursor->data += length;
  cursor->left -= length;
}

// Reads into `image` as RGBA; returns false when libpng failed.
bool decode_rows(ReadCursor* cursor, Image* image, PngError* error) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, error, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, cursor, read_bytes);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  if (w > 1u << 15 || h > 1u << 15) png_error(png, "image too large");
  image->width = static_cast<int>(w);
  image->height = static_cast<int>(h);
  image->rgba.resize(static_cast<std::size_t>(w) * h * 4);  // no exception escapes: sizes bounded
  for (png_uint_32 y = 0; y < h; ++y)
    png_read_row(png, image->rgba.data() + std::size_t{y} * w * 4, nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

std::string encode_png(const Image& image, const PngOptions& options) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw std::runtime_error("cannot encode an empty or inconsistent image as PNG");
  std::string out;
  out.reserve(image.rgba.size() / 16);  // these pictures compress well: few regrowths
  std::vector<png_byte> row(static_cast<std::size_t>(image.width) * 3);
  PngError error;
  if (!encode_rows(image, options, row.data(), &out, &error))
    throw std::runtime_error(std::string("libpng could not encode the image: ") + error.message);
  return out;
}

void write_png(const std::filesystem::path& path, const Image& image, const PngOptions& options) {
  write_file_atomic(path, encode_png(image, options));
}

Image decode_png(std::string_view bytes, const std::string& origin) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    throw std::runtime_error(origin + ": not a PNG file");
  ReadCursor cursor{bytes.data(), bytes.size()};
  Image image;
  PngError error;
  if (!decode_rows(&cursor, &image, &error))
    throw std::runtime_error(origin + ": corrupt PNG data (" + error.message + ")");
  return image;
}

}  // namespace tpgx::render
