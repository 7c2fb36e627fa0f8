#include "render/trajectory_image.hpp"

#include <cstdio>

#include "core/util/atomic_file.hpp"
#include "render/png_writer.hpp"

namespace tpgx::render {

Image render_trajectory(const TrajectoryInput& input, const TrajectoryImageOptions& options,
                        RasterBackend& backend) {
  EpisodeReplay replay(input);
  const Scene scene =
      build_trajectory_scene(input, replay, {options.width, options.height, options.step, false});
  Image image;
  backend.draw(scene, image);
  return image;
}

void write_trajectory_png(const TrajectoryInput& input, const TrajectoryImageOptions& options,
                          const std::filesystem::path& path) {
  const auto backend = make_raster_backend();
  write_png(path, render_trajectory(input, options, *backend));
}

TrajectoryFrames::TrajectoryFrames(const TrajectoryInput& input, int width, int height,
                                   RasterBackend& backend)
    : input_(input), replay_(input), width_(width), height_(height), backend_(backend) {}

void TrajectoryFrames::render(std::size_t k, Image& out) {
  backend_.draw(build_trajectory_scene(input_, replay_, {width_, height_, k, true}), out);
}

std::string frame_file_name(std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05zu.png", k);
  return name;
}

std::size_t write_trajectory_frames(const TrajectoryInput& input, int width, int height,
                                    const std::filesystem::path& dir) {
  const auto backend = make_raster_backend();
  TrajectoryFrames frames(input, width, height, *backend);
  write_directory_atomic(dir, [&](const std::filesystem::path& tmp) {
    Image image;
    for (std::size_t k = 0; k < frames.count(); ++k) {
      frames.render(k, image);
      write_png(tmp / frame_file_name(k), image, kFastPng);
    }
  });
  return frames.count();
}

}  // namespace tpgx::render
