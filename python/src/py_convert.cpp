#include "python/src/py_convert.hpp"

#include <cmath>

#include "core/util/json_config.hpp"

namespace tpgx::python {
namespace {

std::string type_name(py::handle object) {
  return py::str(py::type::handle_of(object).attr("__name__")).cast<std::string>();
}

// json.dumps's `default`: numpy scalars and arrays through their tolist().
py::object numpy_default(py::handle object) {
  if (py::hasattr(object, "tolist") && py::hasattr(object, "dtype")) return object.attr("tolist")();
  throw py::type_error("an object of type " + type_name(object) + " is not JSON data");
}

// numpy's dtype kind of an array-like: 'f', 'i', 'u', 'b', ... ('O' after conversion of a list
// of mixed objects).
char dtype_kind(const py::array& array) { return array.dtype().kind(); }

py::array as_numpy(py::handle values, const std::string& what) {
  if (py::isinstance<py::array>(values)) return py::reinterpret_borrow<py::array>(values);
  try {
    return py::module_::import("numpy").attr("asarray")(values);
  } catch (py::error_already_set& e) {
    throw py::type_error(what + ": expected an array of numbers, got " + type_name(values) + " (" +
                         e.what() + ")");
  }
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

py::object json_to_python(const nlohmann::ordered_json& document) {
  return py::module_::import("json").attr("loads")(document.dump());
}
py::object json_to_python(const nlohmann::json& document) {
  return py::module_::import("json").attr("loads")(document.dump());
}

nlohmann::json python_to_json(py::handle object, const std::string& what) {
  std::string text;
  try {
    py::object dumps = py::module_::import("json").attr("dumps");
    text = dumps(object, py::arg("default") = py::cpp_function(numpy_default),
                 py::arg("allow_nan") = false)
               .cast<std::string>();
  } catch (py::error_already_set& e) {
    if (e.matches(PyExc_ValueError)) throw py::value_error(what + ": " + e.what());
    throw py::type_error(what + ": " + e.what());
  }
  return nlohmann::json::parse(text);
}

bool is_path_like(py::handle object) {
  return py::isinstance<py::str>(object) || py::hasattr(object, "__fspath__");
}

std::string path_argument(py::handle object, const std::string& what) {
  if (!is_path_like(object))
    throw py::type_error(what + ": expected a path (str or os.PathLike), got " + type_name(object));
  return py::str(py::module_::import("os").attr("fspath")(object)).cast<std::string>();
}

forest::ForestConfig config_argument(py::handle config) {
  if (is_path_like(config)) return forest::load_forest_config(path_argument(config, "config"));
  if (py::isinstance<py::dict>(config))
    return forest::forest_config_from_json(python_to_json(config, "config"), "config");
  throw py::type_error(
      "config: expected a path to an env config JSON file or a dict of its fields, got " +
      type_name(config));
}

std::int64_t integer_argument(py::handle value, const std::string& what) {
  if (py::isinstance<py::float_>(value) || !py::hasattr(value, "__index__"))
    throw py::type_error(what + ": expected an integer, got " + type_name(value));
  const py::int_ index = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
  if (!index) throw py::error_already_set();
  try {
    return index.cast<std::int64_t>();
  } catch (const py::cast_error&) {
    throw py::value_error(what + ": " + py::repr(index).cast<std::string>() + " is out of range");
  }
}

std::uint64_t seed_argument(py::handle seed, const std::string& what) {
  if (py::isinstance<py::float_>(seed) || !py::hasattr(seed, "__index__"))
    throw py::type_error(what + ": expected an integer seed, got " + type_name(seed));
  const py::int_ index = py::reinterpret_steal<py::int_>(PyNumber_Index(seed.ptr()));
  if (!index) throw py::error_already_set();
  if (index < py::int_(0) || index >= py::int_(1).attr("__lshift__")(64))
    throw py::value_error(what + ": " + py::repr(index).cast<std::string>() +
                          " is outside [0, 2**64)");
  return index.cast<std::uint64_t>();
}

SeedRange seed_range_argument(py::handle seeds) {
  if (py::isinstance<py::str>(seeds)) return parse_seed_range(seeds.cast<std::string>(), "seeds");
  if (py::isinstance(seeds, py::module_::import("builtins").attr("range"))) {
    if (integer_argument(seeds.attr("step"), "seeds.step") != 1)
      throw py::value_error("seeds: a range of seeds must have step 1");
    const std::uint64_t start = seed_argument(seeds.attr("start"), "seeds.start");
    const std::uint64_t stop = seed_argument(seeds.attr("stop"), "seeds.stop");
    if (stop <= start) throw py::value_error("seeds: the range is empty");
    return {start, stop - 1};
  }
  if (py::isinstance<py::tuple>(seeds) && py::len(seeds) == 2) {
    const py::tuple pair = py::reinterpret_borrow<py::tuple>(seeds);
    const SeedRange r{seed_argument(pair[0], "seeds[0]"), seed_argument(pair[1], "seeds[1]")};
    if (r.last < r.first) throw py::value_error("seeds: the last seed is below the first");
    return r;
  }
  throw py::type_error("seeds: expected \"A..B\", a range or an (A, B) pair, got " +
                       type_name(seeds));
}

DoubleArray observation_argument(py::handle values, int width, bool batch,
                                 const std::string& what) {
  const py::array raw = as_numpy(values, what);
  const char kind = dtype_kind(raw);
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw py::type_error(what + ": expected real numbers, got an array of dtype " +
                         py::str(raw.dtype()).cast<std::string>());
  const std::string expected =
      batch ? "(m, " + std::to_string(width) + ")" : "(" + std::to_string(width) + ",)";
  const bool ok =
      batch ? raw.ndim() == 2 && raw.shape(1) == width : raw.ndim() == 1 && raw.shape(0) == width;
  if (!ok)
    throw py::value_error(what + ": expected shape " + expected + ", got " + shape_text(raw));
  return DoubleArray::ensure(raw);
}

IntArray actions_argument(py::handle values, std::size_t n, const std::string& what) {
  const py::array raw = as_numpy(values, what);
  const char kind = dtype_kind(raw);
  if (kind != 'i' && kind != 'u')
    throw py::type_error(what + ": expected integer actions, got an array of dtype " +
                         py::str(raw.dtype()).cast<std::string>());
  if (raw.ndim() != 1 || static_cast<std::size_t>(raw.shape(0)) != n)
    throw py::value_error(what + ": expected shape (" + std::to_string(n) + ",), got " +
                          shape_text(raw));
  if (kind == 'u' && raw.itemsize() == 8) {
    // uint64 values above 2^63 would wrap to negative int64: they are out of range anyway.
    if (raw.size() > 0 && raw.attr("max")().attr("item")() > py::int_(INT64_MAX))
      throw py::value_error(what + ": an action is out of range");
  }
  return IntArray::ensure(raw);
}

}  // namespace tpgx::python
