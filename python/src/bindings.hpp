#pragma once
// The pieces of the _core extension module, each bound by its own file (module.cpp calls them).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "core/forest/config.hpp"
#include "explain/trace.hpp"
#include "render/raster_backend.hpp"

namespace tpgx::python {

namespace py = pybind11;

void bind_envs(py::module_& m);     // py_envs.cpp: ForestEnvCore, VectorForestEnvCore
void bind_agents(py::module_& m);   // py_agents.cpp: Agent, PpoModel
void bind_explain(py::module_& m);  // py_explain.cpp: render_trace, forest_config, action_label

// An RGBA image as an (height, width, 3) uint8 array (the pictures are opaque).
py::array rgb_array(const render::Image& image);
// A trace dict (Agent.trace) or a trace file, loaded and checked (tpgx::ConfigError).
explain::EpisodeTrace trace_from_python(py::handle trace);
// Every field of a config (forest_config_to_json) as a dict.
py::object config_to_python(const forest::ForestConfig& config);

}  // namespace tpgx::python
