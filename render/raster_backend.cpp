#include "render/raster_backend.hpp"

#include <stdexcept>
#include <string>

#include "render/osmesa_backend.hpp"

namespace tpgx::render {

Rgba Image::at(int column, int row) const {
  if (column < 0 || row < 0 || column >= width || row >= height)
    throw std::out_of_range("pixel (" + std::to_string(column) + ", " + std::to_string(row) +
                            ") is outside the " + std::to_string(width) + "x" +
                            std::to_string(height) + " image");
  const std::size_t i = (static_cast<std::size_t>(row) * width + column) * 4;
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

std::unique_ptr<RasterBackend> make_raster_backend() { return make_osmesa_backend(); }

}  // namespace tpgx::render
