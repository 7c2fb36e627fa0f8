#pragma once
// The join of explain/ and render/: a traced episode as the trajectory picture's input. Here,
// because render/ knows core/ only and both the report and the `render` command need it.
#include "explain/trace.hpp"
#include "render/trajectory_scene.hpp"

namespace tpgx::webview {

// Positions, actions and read beams of every step, the end point and the outcome (a collision
// is drawn at the end point).
render::TrajectoryInput trajectory_from_trace(const explain::EpisodeTrace& trace);

}  // namespace tpgx::webview
