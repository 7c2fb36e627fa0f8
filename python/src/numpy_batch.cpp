#include "python/src/numpy_batch.hpp"

#include <cstring>

#include "core/forest/actions.hpp"

namespace tpgx::python {

NumpyBatch::NumpyBatch(std::size_t n, int width)
    : observations({n, static_cast<std::size_t>(width)}),
      rewards(n),
      x(n),
      y(n),
      vx(n),
      vy(n),
      time(n),
      tpg_score(n),
      terminated(n),
      truncated(n),
      steps(n),
      actions(n),
      seeds(n),
      outcomes(n) {
  out.observations = observations.mutable_data();
  out.rewards = rewards.mutable_data();
  out.terminated = terminated.mutable_data();
  out.truncated = truncated.mutable_data();
  out.x = x.mutable_data();
  out.y = y.mutable_data();
  out.vx = vx.mutable_data();
  out.vy = vy.mutable_data();
  out.time = time.mutable_data();
  out.tpg_score = tpg_score.mutable_data();
  out.steps = steps.mutable_data();
  out.seeds = seeds.mutable_data();
  out.outcomes = outcomes.mutable_data();
  out.actions = actions.mutable_data();
  py::module_ numpy = py::module_::import("numpy");
  outcome_names = numpy.attr("full")(n, py::none(), py::arg("dtype") = "O");
  action_labels = numpy.attr("full")(n, py::none(), py::arg("dtype") = "O");
  has_action = py::array_t<bool>(n);
  const std::pair<const char*, py::array> fields[] = {{"seed", seeds},
                                                      {"step", steps},
                                                      {"time", time},
                                                      {"x", x},
                                                      {"y", y},
                                                      {"vx", vx},
                                                      {"vy", vy},
                                                      {"tpg_score", tpg_score},
                                                      {"outcome", outcome_names},
                                                      {"action", actions},
                                                      {"_action", has_action},
                                                      {"action_label", action_labels},
                                                      {"_action_label", has_action}};
  for (const auto& [name, buffer] : fields)
    info_fields_.push_back({name, buffer, read_only_view(buffer)});
  for (const py::array* a :
       {static_cast<const py::array*>(&observations), static_cast<const py::array*>(&rewards),
        static_cast<const py::array*>(&terminated), static_cast<const py::array*>(&truncated)})
    views_.emplace_back(a, read_only_view(*a));
}

namespace {

void set_item(PyObject*& slot, PyObject* value) {
  if (slot == value) return;
  PyObject* old = slot;
  Py_INCREF(value);
  slot = value;
  Py_XDECREF(old);
}

}  // namespace

void NumpyBatch::refresh_strings(const InfoStrings& strings) {
  const std::size_t n = static_cast<std::size_t>(rewards.shape(0));
  auto** outcome_items = static_cast<PyObject**>(outcome_names.mutable_data());
  auto** label_items = static_cast<PyObject**>(action_labels.mutable_data());
  bool* mask = has_action.mutable_data();
  for (std::size_t i = 0; i < n; ++i) {
    set_item(outcome_items[i], strings.outcome(out.outcomes[i]).ptr());
    mask[i] = out.actions[i] >= 0;
    set_item(label_items[i], mask[i] ? strings.action_label(out.actions[i]).ptr() : Py_None);
  }
}

py::dict NumpyBatch::vector_info(bool copy) const {
  py::dict info;
  for (const Field& f : info_fields_) info[f.name] = copy ? copy_array(f.buffer) : f.view;
  return info;
}

py::object NumpyBatch::hand_out(const py::array& array, bool copy) const {
  if (copy) return copy_array(array);
  for (const auto& [buffer, view] : views_)
    if (buffer == &array) return view;
  return read_only_view(array);
}

py::array copy_array(const py::array& array) {
  if (array.dtype().kind() == 'O') return array.attr("copy")();
  py::array out(array.dtype(),
                std::vector<py::ssize_t>(array.shape(), array.shape() + array.ndim()));
  std::memcpy(out.mutable_data(), array.data(), static_cast<std::size_t>(array.nbytes()));
  return out;
}

py::array read_only_view(const py::array& array) {
  py::array view = array.attr("view")();
  view.attr("flags").attr("writeable") = false;
  return view;
}

InfoStrings::InfoStrings(const forest::ForestConfig& config) {
  for (forest::Outcome o : {forest::Outcome::Running, forest::Outcome::Collision,
                            forest::Outcome::Goal, forest::Outcome::Truncated})
    outcomes_.emplace_back(forest::outcome_name(o));
  for (int a = 0; a < config.nb_actions; ++a) labels_.emplace_back(forest::action_label(config, a));
}

py::list InfoStrings::action_labels() const {
  py::list labels;
  for (const py::str& s : labels_) labels.append(s);
  return labels;
}

}  // namespace tpgx::python
