// Module-level helpers: the full config of a file or dict, action labels, and a traced
// episode's trajectory picture (webview's trace -> render input adapter, the `render` command's).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>

#include "core/forest/actions.hpp"
#include "explain/trace_json.hpp"
#include "python/src/bindings.hpp"
#include "python/src/py_convert.hpp"
#include "render/trajectory_image.hpp"
#include "webview/trace_trajectory.hpp"

namespace tpgx::python {

py::object config_to_python(const forest::ForestConfig& config) {
  return json_to_python(forest::forest_config_to_json(config));
}

explain::EpisodeTrace trace_from_python(py::handle trace) {
  if (is_path_like(trace)) return explain::load_trace(path_argument(trace, "trace"));
  if (!py::isinstance<py::dict>(trace))
    throw py::type_error("trace: expected a trace dict (Agent.trace) or a trace file path");
  return explain::trace_from_json(python_to_json(trace, "trace"), "trace");
}

namespace {

py::array render_trace(py::handle trace, py::handle step, int width, int height) {
  const explain::EpisodeTrace t = trace_from_python(trace);
  const render::TrajectoryInput input = webview::trajectory_from_trace(t);
  render::TrajectoryImageOptions options;
  options.width = width;
  options.height = height;
  if (!step.is_none()) {
    const std::int64_t k = integer_argument(step, "step");
    if (k < 0) throw py::value_error("step: must be >= 0");
    options.step = static_cast<std::size_t>(k);
  }
  const std::unique_ptr<render::RasterBackend> backend = render::make_raster_backend();
  return rgb_array(render::render_trajectory(input, options, *backend));
}

}  // namespace

void bind_explain(py::module_& m) {
  m.def(
      "forest_config", [](py::handle config) { return config_to_python(config_argument(config)); },
      py::arg("config"),
      "Every field of an environment config (a JSON file path or a dict of fields), defaults "
      "filled in, validated.");
  m.def(
      "action_label",
      [](py::handle config, py::handle action) {
        const forest::ForestConfig c = config_argument(config);
        const std::int64_t a = integer_argument(action, "action");
        if (a < 0 || a >= c.nb_actions)
          throw py::value_error("action: " + std::to_string(a) + " is outside [0, " +
                                std::to_string(c.nb_actions) + ")");
        return forest::action_label(c, static_cast<int>(a));
      },
      py::arg("config"), py::arg("action"), "The readable label of an action (\"fwd 0.6 m/s\").");
  m.def("render_trace", &render_trace, py::arg("trace"), py::arg("step") = py::none(),
        py::arg("width") = 0, py::arg("height") = 0,
        "The trajectory picture of a traced episode as an (height, width, 3) uint8 array: "
        "`step` shows the forest, the UAV and the LiDAR fan (read beams highlighted) there.");
}

}  // namespace tpgx::python
