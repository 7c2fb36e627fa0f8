#pragma once
// Conversions between Python objects and the project's values, with the errors a Python user
// expects: TypeError for a wrong kind of argument, ValueError (tpg_explain.ConfigError for file
// and config content) for a wrong value, each naming the argument.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "core/forest/config.hpp"
#include "core/util/seed_range.hpp"

namespace tpgx::python {

namespace py = pybind11;

// A JSON document as Python objects, through its text and Python's json module: the dicts and
// lists are exactly what json.load gives for the CLI's file (keys in document order, non-finite
// doubles as the strings "nan", "inf", "-inf").
py::object json_to_python(const nlohmann::ordered_json& document);
py::object json_to_python(const nlohmann::json& document);
// A Python object (dicts, lists, numbers, strings; numpy scalars and arrays too) as JSON.
// Throws TypeError naming `what` for anything else, ValueError for NaN or infinite floats.
nlohmann::json python_to_json(py::handle object, const std::string& what);

// A str or os.PathLike as a path; TypeError naming `what` otherwise.
std::string path_argument(py::handle object, const std::string& what);
bool is_path_like(py::handle object);

// An environment config: a path to a JSON file, or a dict with the env-config fields (absent
// fields keep their defaults). Throws tpgx::ConfigError naming the file (or "config") and field.
forest::ForestConfig config_argument(py::handle config);

// A forest seed: an integer in [0, 2^64). TypeError / ValueError naming `what`.
std::uint64_t seed_argument(py::handle seed, const std::string& what);
// A seed range: "A..B" (both included, the CLI's syntax), a range with step 1 (Python's end
// excluded), or an (A, B) pair (both included).
SeedRange seed_range_argument(py::handle seeds);

// An integer (int, numpy integer, anything with __index__); TypeError naming `what` otherwise.
std::int64_t integer_argument(py::handle value, const std::string& what);

// Observations as C-contiguous float64: numbers (float, int or bool dtypes), `rows` x `width`
// (rows < 0: one observation of shape (width,)). TypeError for other dtypes, ValueError naming
// the expected shape.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
DoubleArray observation_argument(py::handle values, int width, bool batch, const std::string& what);
// Actions as C-contiguous int64 of shape (n,): integer dtypes only.
using IntArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
IntArray actions_argument(py::handle values, std::size_t n, const std::string& what);

}  // namespace tpgx::python
