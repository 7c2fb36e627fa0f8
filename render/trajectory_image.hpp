#pragma once
// Trajectory pictures end to end: scene (trajectory_scene.hpp), rasterised by a RasterBackend,
// encoded by png_writer.hpp, written atomically.
#include <cstddef>
#include <filesystem>
#include <optional>

#include "render/raster_backend.hpp"
#include "render/trajectory_scene.hpp"

namespace tpgx::render {

struct TrajectoryImageOptions {
  int width = 0, height = 0;        // 0 and 0: default_image_size()
  std::optional<std::size_t> step;  // the decision shown (trees, UAV, LiDAR fan)
};

// One picture of the whole episode. Throws as build_trajectory_scene and the backend.
Image render_trajectory(const TrajectoryInput& input, const TrajectoryImageOptions& options,
                        RasterBackend& backend);
// render_trajectory with the default backend, written as PNG to `path` atomically.
void write_trajectory_png(const TrajectoryInput& input, const TrajectoryImageOptions& options,
                          const std::filesystem::path& path);

// The animation: frame k (k = 0 .. steps) shows the path so far, the forest and the LiDAR fan at
// decision k; the last frame shows the end (markers, collision). Keeps references to the input
// and the backend, which must outlive it.
class TrajectoryFrames {
 public:
  TrajectoryFrames(const TrajectoryInput& input, int width, int height, RasterBackend& backend);
  std::size_t count() const { return input_.steps.size() + 1; }
  // Renders frame `k` into `out`. Increasing k replays incrementally; any order works.
  void render(std::size_t k, Image& out);

 private:
  const TrajectoryInput& input_;
  EpisodeReplay replay_;
  int width_, height_;
  RasterBackend& backend_;
};

// DIR/frame_00000.png ... one per frame, the directory replaced atomically. Returns the count.
std::size_t write_trajectory_frames(const TrajectoryInput& input, int width, int height,
                                    const std::filesystem::path& dir);

// "frame_00042.png".
std::string frame_file_name(std::size_t k);

}  // namespace tpgx::render
