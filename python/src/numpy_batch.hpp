#pragma once
// The numpy arrays a ForestBatch writes into, allocated once per environment: a step fills them
// in place (with the GIL released), and the Python side returns them, views or copies, without
// converting a value.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <vector>

#include "python/src/forest_batch.hpp"

namespace tpgx::python {

namespace py = pybind11;

class InfoStrings;

struct NumpyBatch {
  NumpyBatch(std::size_t n, int width);

  py::array_t<double> observations;  // (n, width)
  py::array_t<double> rewards, x, y, vx, vy, time, tpg_score;
  py::array_t<bool> terminated, truncated;
  py::array_t<std::int64_t> steps, actions;
  py::array_t<std::uint64_t> seeds;
  py::array_t<std::int8_t> outcomes;
  py::array outcome_names, action_labels;  // object arrays of interned str (None: no action)
  py::array_t<bool> has_action;            // actions >= 0 (Gymnasium's "_action" mask)
  BatchOutput out;                         // pointers into the numeric arrays above

  // Refreshes the object arrays and the mask from the codes a step wrote (GIL held).
  void refresh_strings(const InfoStrings& strings);
  // Gymnasium's vector info: one array per key, a `_key` mask for the keys some
  // sub-environments lack (the action of an autoreset step). copy=False hands out read-only
  // views made once, overwritten by the next call; copy=True new arrays.
  py::dict vector_info(bool copy) const;
  // `array` itself as a read-only view made once (copy=False) or a new copy.
  py::object hand_out(const py::array& array, bool copy) const;

 private:
  struct Field {
    const char* name;
    py::array buffer, view;
  };
  std::vector<Field> info_fields_;
  std::vector<std::pair<const py::array*, py::array>> views_;  // buffer -> its read-only view
};

// A read-only view of `array` (no copy): what copy=False returns.
py::array read_only_view(const py::array& array);
// A new array with `array`'s content (numeric dtypes: one allocation and a memcpy).
py::array copy_array(const py::array& array);

// Interned Python strings the infos hand out (no new str per step).
class InfoStrings {
 public:
  explicit InfoStrings(const forest::ForestConfig& config);
  const py::str& outcome(std::int8_t code) const {
    return outcomes_[static_cast<std::size_t>(code)];
  }
  const py::str& action_label(std::int64_t action) const {
    return labels_[static_cast<std::size_t>(action)];
  }
  py::list action_labels() const;

 private:
  std::vector<py::str> outcomes_, labels_;
};

}  // namespace tpgx::python
