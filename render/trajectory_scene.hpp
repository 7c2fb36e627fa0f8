#pragma once
// The trajectory picture as a backend-free scene (as MuJoCo's mjvScene): discs, boxes and line
// segments with RGBA colours in world coordinates (metres), in drawing order. Built from a plain
// TrajectoryInput that the CLI fills from a trace; a RasterBackend (raster_backend.hpp) only
// rasterises it, so tests can check the scene without GL and another backend replaces OSMesa by
// touching one file.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

#include "core/forest/config.hpp"
#include "core/forest/env.hpp"
#include "render/colours.hpp"

namespace tpgx::render {

struct WorldPoint {
  double x = 0, y = 0;
  bool operator==(const WorldPoint&) const = default;
};

// Shapes, in metres. Widths of lines are in pixels, so they stay legible at any image size.
struct Disc {
  WorldPoint centre;
  double radius = 0;
  Rgba colour;
};
struct Box {  // axis-aligned, filled
  WorldPoint min, max;
  Rgba colour;
};
struct LineSegment {
  WorldPoint from, to;
  Rgba colour;
};
struct LineBatch {
  std::vector<LineSegment> segments;
  float width_px = 1;
};
using Shape = std::variant<Disc, Box, LineBatch>;

// World to pixels: the world rectangle [min, max] covers the whole image, with one scale on both
// axes. Pixel (column c, row r) covers [c, c + 1) x [r, r + 1); row 0 is the top of the image.
struct Viewport {
  int width = 0, height = 0;
  WorldPoint min, max;
  double pixels_per_metre() const { return width / (max.x - min.x); }
  // The pixel that contains the world point (may lie outside the image).
  std::pair<int, int> pixel_of(WorldPoint p) const;
};
// [lo, hi] grown by `margin` metres on every side, centred in width x height pixels.
Viewport fit_viewport(WorldPoint lo, WorldPoint hi, double margin, int width, int height);

struct Scene {
  Viewport view;
  Rgba background;
  std::vector<Shape> shapes;  // back to front
};

// One decision of a traced episode.
struct TrajectoryStep {
  double x = 0, y = 0;                    // UAV centre when the decision was made
  int action = 0;                         // the action it chose
  std::vector<std::uint16_t> read_beams;  // LiDAR beams (observation indices) the decision read
};

// What the trajectory picture needs from a trace. An episode is a pure function of (env, seed,
// actions), so the trees and LiDAR at any step are recomputed by replay, not stored.
struct TrajectoryInput {
  forest::ForestConfig env;
  std::uint64_t seed = 0;
  std::vector<TrajectoryStep> steps;
  WorldPoint end;  // UAV centre after the last step
  forest::Outcome outcome = forest::Outcome::Running;
  std::optional<WorldPoint> collision;  // where it hit a tree (for a collision: `end` if absent)
};

// Replays (env, seed) with `actions`, recording positions, end and outcome; `read_beams`, when
// not empty, gives each step's read set. Throws std::invalid_argument when an action is out of
// range or the episode ends before the actions do.
TrajectoryInput trajectory_from_actions(
    const forest::ForestConfig& env, std::uint64_t seed, const std::vector<int>& actions,
    const std::vector<std::vector<std::uint16_t>>& read_beams = {});

// The heading of an action: the dominant axis of its commanded velocity.
Heading action_heading(const forest::ForestConfig& env, int action);

// The x range a moving tree covered over the episode (it never changes y).
struct TreeSweep {
  double y = 0, r = 0, x_min = 0, x_max = 0;
};

// The episode replayed from its input, to show the forest at any step. Checks the recorded
// positions against the replay: a trace whose config or seed does not match fails loudly.
// Keeps a reference to the input, which must outlive it.
class EpisodeReplay {
 public:
  // Replays the whole episode once (for the sweeps and the checks). Throws std::invalid_argument
  // naming the step when an action is invalid, the episode ends early, or a recorded position
  // differs from the replay's.
  explicit EpisodeReplay(const TrajectoryInput& input);

  // Moves to the state in which decision k was made (k == steps: after the last step). Moving
  // forward steps incrementally; moving back restarts from the seed.
  void seek(std::size_t k);
  std::size_t step() const { return env_.steps(); }
  const forest::ForestEnv& env() const { return env_; }
  const std::vector<TreeSweep>& sweeps() const { return sweeps_; }

 private:
  void check_position(std::size_t k) const;
  void advance();

  const TrajectoryInput& input_;
  forest::ForestEnv env_;
  std::vector<TreeSweep> sweeps_;
};

struct TrajectorySceneRequest {
  int width = 0, height = 0;        // pixels; 0 and 0: default_image_size()
  std::optional<std::size_t> step;  // the decision shown: trees there, UAV body, LiDAR fan
  bool path_until_step = false;     // animation frames: the path so far, end markers at the end
};

// 40 pixels per metre over the area and its margin.
std::pair<int, int> default_image_size(const forest::ForestConfig& env);

// The scene: outside and area, moving trees' sweeps, goal line, trees (moving ones at the shown
// step, else at the end), the path coloured by heading, at the shown step the LiDAR fan (read
// beams highlighted) and the UAV body, then start, end and collision markers. Seeks `replay`.
// Throws std::invalid_argument for a step beyond the episode or a size below 16 pixels.
Scene build_trajectory_scene(const TrajectoryInput& input, EpisodeReplay& replay,
                             const TrajectorySceneRequest& request);

}  // namespace tpgx::render
