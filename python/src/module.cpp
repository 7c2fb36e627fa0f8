// tpg_explain._core: the C++ extension behind the tpg_explain package (docs/python.md).
#include <pybind11/pybind11.h>

#include "core/util/json_config.hpp"
#include "python/src/bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "tpg-explain's drone forest, agents and explanations (C++ core).";
  // Bad files and fields: a ValueError subclass carrying the CLI's message (file and field).
  py::register_exception<tpgx::ConfigError>(m, "ConfigError", PyExc_ValueError);
  tpgx::python::bind_envs(m);
  tpgx::python::bind_agents(m);
  tpgx::python::bind_explain(m);
}
