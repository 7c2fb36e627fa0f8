#pragma once
// The small interface between a Scene and the pixels: a backend rasterises a scene into an RGBA
// image. OSMesa (osmesa_backend.hpp) is the one today; Mesa upstream is dropping OSMesa, and an
// EGL surfaceless backend would implement this same interface.
#include <cstdint>
#include <memory>
#include <vector>

#include "render/colours.hpp"
#include "render/trajectory_scene.hpp"

namespace tpgx::render {

// 8-bit RGBA, rows from the top of the picture.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4
  Rgba at(int column, int row) const;
  bool operator==(const Image&) const = default;
};

class RasterBackend {
 public:
  virtual ~RasterBackend() = default;
  // Rasterises `scene` into `out` (resized to the scene's viewport; its storage is reused).
  // Deterministic: the same scene gives the same pixels. Throws std::runtime_error on failure.
  virtual void draw(const Scene& scene, Image& out) = 0;
  virtual const char* name() const = 0;
};

// The default backend (OSMesa). A backend and its images belong to the thread that uses it.
std::unique_ptr<RasterBackend> make_raster_backend();

}  // namespace tpgx::render
