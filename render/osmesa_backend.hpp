#pragma once
// The OSMesa backend: software OpenGL into a memory buffer (no display, no GPU). The only file
// of the project that includes GL/osmesa.h is osmesa_backend.cpp.
//
// Determinism: before its first context the backend sets LP_NUM_THREADS=0 (llvmpipe rasterises
// on the calling thread) unless the variable is already set; anti-aliasing stays off, and blending
// is plain source-over.
#include <memory>

#include "render/raster_backend.hpp"

namespace tpgx::render {

// Throws std::runtime_error when OSMesa cannot create a context.
std::unique_ptr<RasterBackend> make_osmesa_backend();

}  // namespace tpgx::render
