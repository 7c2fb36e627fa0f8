// Trajectory pictures: the scene holds what the episode had, pixels at known world positions have
// their colours, renders are identical, frames replay the episode, PNG round-trips.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/forest/forest.hpp"
#include "core/util/atomic_file.hpp"
#include "render/png_writer.hpp"
#include "render/trajectory_image.hpp"

namespace tpgx::render {
namespace {

constexpr int kForwardFast = 9;  // fwd 1.0 m/s
constexpr int kRightFast = 39;   // right 1.0 m/s

// 30 steps forward then 20 to the right in a static forest, no collision (seed chosen so).
TrajectoryInput static_episode() {
  const forest::ForestConfig config;
  std::vector<int> actions(30, kForwardFast);
  actions.insert(actions.end(), 20, kRightFast);
  for (std::uint64_t seed = 1;; ++seed) {
    try {
      TrajectoryInput input = trajectory_from_actions(config, seed, actions);
      if (input.outcome == forest::Outcome::Running) return input;
    } catch (const std::invalid_argument&) {}
  }
}

double distance_to_path(const TrajectoryInput& input, WorldPoint p) {
  double best = std::hypot(p.x - input.end.x, p.y - input.end.y);
  for (const auto& s : input.steps) best = std::min(best, std::hypot(p.x - s.x, p.y - s.y));
  return best;
}

Rgba pixel_at(const Image& image, const Viewport& view, WorldPoint p) {
  const auto [c, r] = view.pixel_of(p);
  return image.at(c, r);
}

Viewport view_of(const TrajectoryInput& input, int w = 0, int h = 0) {
  EpisodeReplay replay(input);
  return build_trajectory_scene(input, replay, {w, h, std::nullopt, false}).view;
}

TEST(TrajectoryScene, ViewportKeepsTheAspectAndCentres) {
  const Viewport v = fit_viewport({-10, -2}, {10, 24}, 0.5, 400, 400);
  EXPECT_DOUBLE_EQ(v.pixels_per_metre(), 400 / 27.0);
  EXPECT_DOUBLE_EQ((v.min.x + v.max.x) / 2, 0);
  EXPECT_DOUBLE_EQ((v.min.y + v.max.y) / 2, 11);
  EXPECT_EQ(v.pixel_of({v.min.x + 1e-9, v.max.y - 1e-9}), (std::pair<int, int>{0, 0}));
}

TEST(TrajectoryScene, HoldsTreesPathAndMarkers) {
  const TrajectoryInput input = static_episode();
  EpisodeReplay replay(input);
  const Scene scene = build_trajectory_scene(input, replay, {});
  std::size_t trees = 0, path_segments = 0;
  for (const Shape& s : scene.shapes) {
    if (const auto* d = std::get_if<Disc>(&s); d && d->colour == palette::kStaticTree) ++trees;
    if (const auto* l = std::get_if<LineBatch>(&s))
      for (const auto& seg : l->segments)
        if (seg.colour == palette::kForward || seg.colour == palette::kRight) ++path_segments;
  }
  EXPECT_EQ(trees, forest::generate_forest(input.env, input.seed).size());
  EXPECT_EQ(path_segments, 50u);
  EXPECT_EQ(scene.view.width, 840);
  EXPECT_EQ(scene.view.height, 1080);
}

TEST(TrajectoryScene, HeadingsFollowTheActions) {
  const forest::ForestConfig c;
  EXPECT_EQ(action_heading(c, 0), Heading::kForward);
  EXPECT_EQ(action_heading(c, 15), Heading::kLeft);
  EXPECT_EQ(action_heading(c, 25), Heading::kBackward);
  EXPECT_EQ(action_heading(c, 39), Heading::kRight);
}

TEST(TrajectoryScene, ReplayRejectsATraceThatDoesNotMatch) {
  TrajectoryInput input = static_episode();
  input.steps[5].x += 0.1;
  EXPECT_THROW(EpisodeReplay{input}, std::invalid_argument);
  input = static_episode();
  input.seed += 1;  // another forest: same path, but may still replay; the end position holds
  input.end.x += 1;
  EXPECT_THROW(EpisodeReplay{input}, std::invalid_argument);
  EXPECT_THROW(trajectory_from_actions(forest::ForestConfig{}, 1, {40}), std::invalid_argument);
}

TEST(TrajectoryImage, PixelsHaveTheirColours) {
  const TrajectoryInput input = static_episode();
  const auto backend = make_raster_backend();
  const Image image = render_trajectory(input, {}, *backend);
  const Viewport view = view_of(input);
  ASSERT_EQ(image.width, 840);

  std::size_t checked = 0;
  for (const forest::Tree& t : forest::generate_forest(input.env, input.seed)) {
    if (distance_to_path(input, {t.x, t.y}) < t.r + 0.5) continue;
    EXPECT_EQ(pixel_at(image, view, {t.x, t.y}), palette::kStaticTree) << t.x << ", " << t.y;
    ++checked;
  }
  EXPECT_GT(checked, 20u);
  EXPECT_EQ(pixel_at(image, view, {0, 0}), palette::kStart);
  EXPECT_EQ(pixel_at(image, view, input.end), palette::kEnd);
  // The goal line where no tree covers it.
  const auto trees = forest::generate_forest(input.env, input.seed);
  for (double x = -9.5; x < 9.5; x += 0.5) {
    bool covered = false;
    for (const auto& t : trees)
      covered |= std::hypot(t.x - x, t.y - input.env.goal_y()) < t.r + 0.1;
    if (covered) continue;
    EXPECT_EQ(pixel_at(image, view, {x, input.env.goal_y()}), palette::kGoal) << x;
    break;
  }
  const auto mid = [&](std::size_t k) {
    return WorldPoint{(input.steps[k].x + input.steps[k + 1].x) / 2,
                      (input.steps[k].y + input.steps[k + 1].y) / 2};
  };
  EXPECT_EQ(pixel_at(image, view, mid(20)), palette::kForward);
  EXPECT_EQ(pixel_at(image, view, mid(45)), palette::kRight);
  EXPECT_EQ(pixel_at(image, view, {-9.9, 0}), palette::kArea);
  EXPECT_EQ(pixel_at(image, view, {-10.3, 0}), palette::kOutside);
}

TEST(TrajectoryImage, TwoRendersAreIdentical) {
  const TrajectoryInput input = static_episode();
  const TrajectoryImageOptions options{0, 0, 25};
  const Image a = render_trajectory(input, options, *make_raster_backend());
  const auto backend = make_raster_backend();
  const Image b = render_trajectory(input, options, *backend);
  const Image c = render_trajectory(input, options, *backend);
  EXPECT_TRUE(a == b);
  EXPECT_TRUE(b == c);
  EXPECT_EQ(encode_png(a), encode_png(b));
}

TEST(TrajectoryImage, LidarFanHighlightsTheReadBeams) {
  TrajectoryInput input = static_episode();
  const std::size_t k = 10;
  input.steps[k].read_beams = {18, 20};  // 90 and 100 degrees: ahead
  EpisodeReplay replay(input);
  replay.seek(k);
  const double ahead = replay.env().lidar_distances()[18];
  const double side = replay.env().lidar_distances()[0];
  ASSERT_GT(ahead, 0.6);
  ASSERT_GT(side, 0.6);
  const Image image = render_trajectory(input, {0, 0, k}, *make_raster_backend());
  const Viewport view = view_of(input);
  const WorldPoint uav{input.steps[k].x, input.steps[k].y};
  EXPECT_EQ(pixel_at(image, view, {uav.x, uav.y + 0.5}), palette::kBeamRead);
  EXPECT_EQ(pixel_at(image, view, uav), palette::kUav);
  const Rgba faint = pixel_at(image, view, {uav.x + 0.5, uav.y});
  EXPECT_NE(faint, palette::kArea);
  EXPECT_NE(faint, palette::kBeamRead);
  EXPECT_GT(faint.r, 150);  // faint: mostly the background through it
}

TEST(TrajectoryImage, MovingTreesAtTheStepWithTheirSweep) {
  forest::ForestConfig config;
  config.y_static_limit = 14;  // rows of moving trees above 14 m
  const TrajectoryInput input = trajectory_from_actions(config, 3, std::vector<int>(20, 0));
  EpisodeReplay replay(input);
  ASSERT_FALSE(replay.sweeps().empty());
  const std::size_t k = 12;
  const Scene scene = build_trajectory_scene(input, replay, {0, 0, k, false});
  std::vector<forest::Tree> moved = forest::generate_forest(config, input.seed);
  for (std::size_t s = 0; s < k; ++s)
    for (auto& t : moved) forest::advance_tree(t, config.sim_step, config.x_lim);
  std::size_t moving = 0, sweeps = 0;
  for (const Shape& s : scene.shapes) {
    if (const auto* b = std::get_if<Box>(&s); b && b->colour == palette::kTreeSweep) ++sweeps;
    if (const auto* d = std::get_if<Disc>(&s); d && d->colour == palette::kMovingTree) {
      const bool found = std::any_of(moved.begin(), moved.end(), [&](const forest::Tree& t) {
        return t.vx != 0 && t.x == d->centre.x && t.y == d->centre.y;
      });
      EXPECT_TRUE(found) << d->centre.x << ", " << d->centre.y;
      ++moving;
    }
  }
  EXPECT_EQ(moving, replay.sweeps().size());
  EXPECT_EQ(sweeps, moving);
  const Image image = render_trajectory(input, {0, 0, k}, *make_raster_backend());
  const Viewport view = scene.view;
  for (const auto& t : moved)
    if (t.vx != 0 && t.r > 0.3) {
      EXPECT_EQ(pixel_at(image, view, {t.x, t.y}), palette::kMovingTree);
      break;
    }
}

TEST(TrajectoryImage, FramesShowThePathSoFar) {
  const TrajectoryInput input = static_episode();
  const auto backend = make_raster_backend();
  TrajectoryFrames frames(input, 420, 540, *backend);
  ASSERT_EQ(frames.count(), 51u);
  const Viewport view = view_of(input, 420, 540);
  const WorldPoint mid{input.steps[40].x, input.steps[40].y + 0.0};
  Image first, last, again;
  frames.render(0, first);
  frames.render(50, last);
  frames.render(0, again);  // backwards: replays from the seed
  EXPECT_TRUE(first == again);
  EXPECT_NE(pixel_at(first, view, mid), palette::kRight);
  EXPECT_EQ(pixel_at(last, view, {(input.steps[40].x + input.steps[41].x) / 2, input.steps[40].y}),
            palette::kRight);
}

TEST(TrajectoryImage, FramesDirectoryAndSize) {
  TrajectoryInput input = static_episode();
  input.steps.resize(5);
  input = trajectory_from_actions(input.env, input.seed, std::vector<int>(5, kForwardFast));
  const auto dir = std::filesystem::temp_directory_path() / "tpgx_render_frames_test";
  std::filesystem::remove_all(dir);
  EXPECT_EQ(write_trajectory_frames(input, 200, 100, dir), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    const Image image = decode_png(read_file(dir / frame_file_name(k)), frame_file_name(k));
    EXPECT_EQ(image.width, 200);
    EXPECT_EQ(image.height, 100);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / frame_file_name(6)));
  std::filesystem::remove_all(dir);
  EXPECT_THROW(render_trajectory(input, {8, 8, std::nullopt}, *make_raster_backend()),
               std::invalid_argument);
  EXPECT_THROW(render_trajectory(input, {0, 0, 6}, *make_raster_backend()), std::invalid_argument);
}

TEST(Png, RoundTripsAndRejectsGarbage) {
  Image image{3, 2, {}};
  for (int i = 0; i < 6; ++i)
    image.rgba.insert(image.rgba.end(), {std::uint8_t(40 * i), 7, 200, 255});
  const std::string bytes = encode_png(image);
  EXPECT_TRUE(decode_png(bytes, "x.png") == image);
  EXPECT_EQ(bytes, encode_png(image));
  EXPECT_THROW(decode_png("not a png at all", "y.png"), std::runtime_error);
  EXPECT_THROW(decode_png(bytes.substr(0, bytes.size() / 2), "z.png"), std::runtime_error);
}

}  // namespace
}  // namespace tpgx::render
