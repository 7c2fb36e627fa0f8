#include "webview/trace_trajectory.hpp"

namespace tpgx::webview {

render::TrajectoryInput trajectory_from_trace(const explain::EpisodeTrace& trace) {
  render::TrajectoryInput input;
  input.env = trace.config.require_forest("the trajectory picture");
  input.seed = trace.seed;
  input.steps.reserve(trace.steps.size());
  for (std::size_t k = 0; k < trace.steps.size(); ++k) {
    const explain::TraceStep& s = trace.steps[k];
    input.steps.push_back({s.x, s.y, s.action_id, trace.read_beams(k)});
  }
  input.end = {trace.final_x, trace.final_y};
  input.outcome = trace.outcome;
  if (trace.outcome == forest::Outcome::Collision) input.collision = input.end;
  return input;
}

}  // namespace tpgx::webview
