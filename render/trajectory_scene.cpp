#include "render/trajectory_scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/forest/actions.hpp"

namespace tpgx::render {
namespace {

constexpr double kPixelsPerMetre = 40;
constexpr double kMarginMetres = 0.5;
constexpr double kPositionTolerance = 1e-6;  // m: a trace's positions may be rounded in text
constexpr int kMinImageSide = 16;

// One step of the replay; errors name the step and say what went wrong.
void step_checked(forest::ForestEnv& env, int action, std::size_t k) {
  if (env.done())
    throw std::invalid_argument("step " + std::to_string(k) + ": the episode already ended (" +
                                forest::outcome_name(env.outcome()) + ") in the replay");
  try {
    env.step(action);
  } catch (const std::out_of_range& e) {
    throw std::invalid_argument("step " + std::to_string(k) + ": " + e.what());
  }
}

}  // namespace

std::pair<int, int> Viewport::pixel_of(WorldPoint p) const {
  const double s = pixels_per_metre();
  return {static_cast<int>(std::floor((p.x - min.x) * s)),
          static_cast<int>(std::floor((max.y - p.y) * s))};
}

Viewport fit_viewport(WorldPoint lo, WorldPoint hi, double margin, int width, int height) {
  const double w = hi.x - lo.x + 2 * margin, h = hi.y - lo.y + 2 * margin;
  const double scale = std::min(width / w, height / h);
  const double cx = (lo.x + hi.x) / 2, cy = (lo.y + hi.y) / 2;
  const double half_w = width / scale / 2, half_h = height / scale / 2;
  return {width, height, {cx - half_w, cy - half_h}, {cx + half_w, cy + half_h}};
}

TrajectoryInput trajectory_from_actions(const forest::ForestConfig& env, std::uint64_t seed,
                                        const std::vector<int>& actions,
                                        const std::vector<std::vector<std::uint16_t>>& read_beams) {
  if (!read_beams.empty() && read_beams.size() != actions.size())
    throw std::invalid_argument("read sets for " + std::to_string(read_beams.size()) +
                                " steps, actions for " + std::to_string(actions.size()));
  TrajectoryInput input{env, seed, {}, {}, forest::Outcome::Running, std::nullopt};
  forest::ForestEnv sim(env);
  sim.reset(seed);
  for (std::size_t k = 0; k < actions.size(); ++k) {
    input.steps.push_back({sim.x(), sim.y(), actions[k],
                           read_beams.empty() ? std::vector<std::uint16_t>{} : read_beams[k]});
    step_checked(sim, actions[k], k);
  }
  input.end = {sim.x(), sim.y()};
  input.outcome = sim.outcome();
  if (input.outcome == forest::Outcome::Collision) input.collision = input.end;
  return input;
}

Heading action_heading(const forest::ForestConfig& env, int action) {
  const forest::ActionVelocity v = forest::action_velocity(env, action);
  if (std::abs(v.vy) >= std::abs(v.vx)) return v.vy >= 0 ? Heading::kForward : Heading::kBackward;
  return v.vx < 0 ? Heading::kLeft : Heading::kRight;
}

EpisodeReplay::EpisodeReplay(const TrajectoryInput& input) : input_(input), env_(input.env) {
  env_.reset(input.seed);
  std::vector<std::size_t> moving;
  for (std::size_t i = 0; i < env_.trees().size(); ++i) {
    const forest::Tree& t = env_.trees()[i];
    if (t.vx == 0) continue;
    moving.push_back(i);
    sweeps_.push_back({t.y, t.r, t.x, t.x});
  }
  for (std::size_t k = 0; k < input.steps.size(); ++k) {
    advance();
    for (std::size_t m = 0; m < moving.size(); ++m) {
      const double x = env_.trees()[moving[m]].x;
      sweeps_[m].x_min = std::min(sweeps_[m].x_min, x);
      sweeps_[m].x_max = std::max(sweeps_[m].x_max, x);
    }
  }
  const WorldPoint end{env_.x(), env_.y()};
  if (std::abs(end.x - input.end.x) > kPositionTolerance ||
      std::abs(end.y - input.end.y) > kPositionTolerance)
    throw std::invalid_argument("the recorded end (" + std::to_string(input.end.x) + ", " +
                                std::to_string(input.end.y) + ") differs from the replay's (" +
                                std::to_string(end.x) + ", " + std::to_string(end.y) +
                                "): the trace does not match its config and seed");
}

void EpisodeReplay::check_position(std::size_t k) const {
  const TrajectoryStep& s = input_.steps[k];
  if (std::abs(s.x - env_.x()) > kPositionTolerance ||
      std::abs(s.y - env_.y()) > kPositionTolerance)
    throw std::invalid_argument(
        "step " + std::to_string(k) + ": the recorded UAV position (" + std::to_string(s.x) + ", " +
        std::to_string(s.y) + ") differs from the replay's (" + std::to_string(env_.x()) + ", " +
        std::to_string(env_.y()) + "): the trace does not match its config and seed");
}

void EpisodeReplay::advance() {
  const std::size_t k = step();
  check_position(k);
  step_checked(env_, input_.steps[k].action, k);
}

void EpisodeReplay::seek(std::size_t k) {
  if (k > input_.steps.size())
    throw std::invalid_argument("step " + std::to_string(k) + " is beyond the episode (" +
                                std::to_string(input_.steps.size()) + " steps)");
  if (k < step()) env_.reset(input_.seed);
  while (step() < k) advance();
}

std::pair<int, int> default_image_size(const forest::ForestConfig& env) {
  const double w = env.x_lim.max - env.x_lim.min + 2 * kMarginMetres;
  const double h = env.y_lim.max - env.y_lim.min + 2 * kMarginMetres;
  return {static_cast<int>(std::lround(w * kPixelsPerMetre)),
          static_cast<int>(std::lround(h * kPixelsPerMetre))};
}

namespace {

// The path up to `path_end` steps, one segment per step, coloured by the step's heading.
LineBatch path_segments(const TrajectoryInput& input, std::size_t path_end) {
  const std::size_t n = input.steps.size();
  LineBatch path{{}, 3};
  path.segments.reserve(path_end);
  for (std::size_t k = 0; k < path_end; ++k) {
    const TrajectoryStep& s = input.steps[k];
    const WorldPoint to =
        k + 1 < n ? WorldPoint{input.steps[k + 1].x, input.steps[k + 1].y} : input.end;
    path.segments.push_back({{s.x, s.y}, to, heading_colour(action_heading(input.env, s.action))});
  }
  return path;
}

// The LiDAR fan from the replay's UAV: the unread beams faint, then the read ones over them.
void add_lidar_fan(const forest::ForestEnv& env, const std::vector<std::uint16_t>& read,
                   std::vector<Shape>& shapes) {
  const WorldPoint uav{env.x(), env.y()};
  const int beams = env.config().n_lidar_beams;
  LineBatch faint{{}, 1}, bright{{}, 2};
  for (int i = 0; i < beams; ++i) {
    const double angle = 2 * M_PI * i / beams, d = env.lidar_distances()[i];
    const WorldPoint hit{uav.x + d * std::cos(angle), uav.y + d * std::sin(angle)};
    const bool is_read = std::find(read.begin(), read.end(), i) != read.end();
    (is_read ? bright : faint)
        .segments.push_back({uav, hit, is_read ? palette::kBeamRead : palette::kBeamUnread});
  }
  shapes.push_back(std::move(faint));
  shapes.push_back(std::move(bright));
}

// The end marker, and the collision marker over it when the episode ended on a tree.
void add_end_markers(const TrajectoryInput& input, double marker, double px,
                     std::vector<Shape>& shapes) {
  shapes.push_back(Disc{input.end, marker, palette::kEndRing});
  shapes.push_back(Disc{input.end, marker - 2 * px, palette::kEnd});
  std::optional<WorldPoint> hit = input.collision;
  if (!hit && input.outcome == forest::Outcome::Collision) hit = input.end;
  if (!hit) return;
  const double r = 1.5 * marker;
  shapes.push_back(Disc{*hit, r, palette::kCollision});
  shapes.push_back(
      LineBatch{{{{hit->x - r, hit->y - r}, {hit->x + r, hit->y + r}, palette::kCollisionCross},
                 {{hit->x - r, hit->y + r}, {hit->x + r, hit->y - r}, palette::kCollisionCross}},
                2});
}

}  // namespace

Scene build_trajectory_scene(const TrajectoryInput& input, EpisodeReplay& replay,
                             const TrajectorySceneRequest& request) {
  const forest::ForestConfig& c = input.env;
  const std::size_t n = input.steps.size();
  auto [width, height] = default_image_size(c);
  if (request.width != 0 || request.height != 0) {
    width = request.width;
    height = request.height;
  }
  if (width < kMinImageSide || height < kMinImageSide)
    throw std::invalid_argument("image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is below " +
                                std::to_string(kMinImageSide) + " pixels");
  if (request.step && *request.step > n)
    throw std::invalid_argument("step " + std::to_string(*request.step) +
                                " is beyond the episode (" + std::to_string(n) + " steps)");
  const std::size_t shown = request.step.value_or(n);  // the forest is shown at this step
  const std::size_t path_end = request.path_until_step ? shown : n;

  Scene scene;
  scene.view = fit_viewport({c.x_lim.min, c.y_lim.min}, {c.x_lim.max, c.y_lim.max}, kMarginMetres,
                            width, height);
  scene.background = palette::kOutside;
  const double px = 1 / scene.view.pixels_per_metre();  // one pixel, in metres
  auto& shapes = scene.shapes;
  shapes.push_back(Box{{c.x_lim.min, c.y_lim.min}, {c.x_lim.max, c.y_lim.max}, palette::kArea});
  for (const TreeSweep& s : replay.sweeps())
    shapes.push_back(
        Box{{s.x_min - s.r, s.y - s.r}, {s.x_max + s.r, s.y + s.r}, palette::kTreeSweep});
  shapes.push_back(
      LineBatch{{{{c.x_lim.min, c.goal_y()}, {c.x_lim.max, c.goal_y()}, palette::kGoal}}, 3});

  replay.seek(shown);
  for (const forest::Tree& t : replay.env().trees())
    shapes.push_back(
        Disc{{t.x, t.y}, t.r, t.vx == 0 ? palette::kStaticTree : palette::kMovingTree});
  shapes.push_back(path_segments(input, path_end));
  if (request.step) {
    if (shown < n) add_lidar_fan(replay.env(), input.steps[shown].read_beams, shapes);
    const double hw = c.drone_width / 2, hh = c.drone_height / 2;
    const WorldPoint uav{replay.env().x(), replay.env().y()};
    shapes.push_back(Box{{uav.x - hw, uav.y - hh}, {uav.x + hw, uav.y + hh}, palette::kUav});
  }

  const double marker = 6 * px;
  const WorldPoint start = n > 0 ? WorldPoint{input.steps[0].x, input.steps[0].y} : input.end;
  shapes.push_back(Disc{start, marker, palette::kStart});
  if (path_end == n) add_end_markers(input, marker, px, shapes);
  return scene;
}

}  // namespace tpgx::render
