// ForestEnv and VectorForestEnv, the C++ halves of tpg_explain's Gymnasium-style environments
// (tpg_explain/envs.py adds the spaces and the gymnasium.Env base). Both step a ForestBatch, so
// a vector environment is n single environments by construction.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <vector>

#include "python/src/bindings.hpp"
#include "python/src/forest_batch.hpp"
#include "python/src/numpy_batch.hpp"
#include "python/src/py_convert.hpp"
#include "python/src/step_pool.hpp"
#include "render/raster_backend.hpp"
#include "render/trajectory_image.hpp"
#include "render/trajectory_scene.hpp"

namespace tpgx::python {
namespace {

void check_options(py::handle options, const char* who) {
  if (options.is_none()) return;
  if (!py::isinstance<py::dict>(options))
    throw py::type_error(std::string(who) + ": options must be a dict or None");
  for (const auto& item : py::reinterpret_borrow<py::dict>(options))
    throw py::value_error(std::string(who) + ": unknown option '" +
                          py::str(item.first).cast<std::string>() + "' (there are none)");
}

std::vector<std::uint64_t> seed_list(py::handle seeds, std::size_t n, const char* what) {
  std::vector<std::uint64_t> out;
  if (py::isinstance<py::str>(seeds) || !py::hasattr(seeds, "__iter__"))
    throw py::type_error(std::string(what) + ": expected a list of " + std::to_string(n) +
                         " integer seeds");
  for (py::handle s : seeds) out.push_back(seed_argument(s, what));
  if (out.size() != n)
    throw py::value_error(std::string(what) + ": " + std::to_string(out.size()) + " seeds for " +
                          std::to_string(n) + " environments");
  return out;
}

// ---- ForestEnv --------------------------------------------------------------------------------

class PyForestEnv {
 public:
  PyForestEnv(py::handle config, const std::string& reward, bool copy)
      : config_(config_argument(config)),
        batch_(config_, {0}, reward_kind_from_name(reward), /*autoreset=*/false),
        buffers_(1, config_.observation_size()),
        strings_(config_),
        copy_(copy),
        observation_view_(read_only_view(buffers_.observations.attr("reshape")(-1))) {
    actions_.reserve(static_cast<std::size_t>(config_.max_steps));
  }

  py::tuple reset(py::handle seed, py::handle options) {
    check_options(options, "reset");
    std::optional<std::uint64_t> s;
    if (!seed.is_none()) s = seed_argument(seed, "seed");
    batch_.reset({s}, buffers_.out);
    actions_.clear();
    return py::make_tuple(observation(), info(false));
  }

  py::tuple step(py::handle action) {
    const std::int64_t a = integer_argument(action, "action");
    batch_.check_actions(&a);
    batch_.step(&a, buffers_.out, 0, 1);
    actions_.push_back(static_cast<int>(a));
    return py::make_tuple(observation(), buffers_.out.rewards[0], buffers_.out.terminated[0],
                          buffers_.out.truncated[0], info(true));
  }

  // The episode so far through render/: the trajectory scene of the replayed actions, the
  // current step shown (trees, UAV body, LiDAR fan), rasterised by the default backend.
  py::array render(int width, int height) {
    if (!backend_) backend_ = render::make_raster_backend();
    const render::TrajectoryInput input =
        render::trajectory_from_actions(config_, batch_.env(0).seed(), actions_);
    render::TrajectoryImageOptions options;
    options.width = width;
    options.height = height;
    options.step = actions_.size();
    return rgb_array(render::render_trajectory(input, options, *backend_));
  }

  py::array trees() const {
    const auto& trees = batch_.env(0).trees();
    py::array_t<double> out({trees.size(), std::size_t{4}});
    auto w = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < trees.size(); ++i) {
      w(i, 0) = trees[i].x;
      w(i, 1) = trees[i].y;
      w(i, 2) = trees[i].r;
      w(i, 3) = trees[i].vx;
    }
    return out;
  }

  const forest::ForestConfig& config() const { return config_; }
  py::list action_labels() const { return strings_.action_labels(); }
  std::vector<int> episode_actions() const { return actions_; }

 private:
  py::object observation() const {
    if (!copy_) return observation_view_;
    return py::array_t<double>(config_.observation_size(), buffers_.out.observations);
  }

  py::dict info(bool after_step) const {
    const BatchOutput& o = buffers_.out;
    py::dict d;
    d["seed"] = o.seeds[0];
    d["step"] = o.steps[0];
    d["time"] = o.time[0];
    d["x"] = o.x[0];
    d["y"] = o.y[0];
    d["vx"] = o.vx[0];
    d["vy"] = o.vy[0];
    d["tpg_score"] = o.tpg_score[0];
    d["outcome"] = strings_.outcome(o.outcomes[0]);
    if (after_step) {
      d["action"] = o.actions[0];
      d["action_label"] = strings_.action_label(o.actions[0]);
    }
    return d;
  }

  forest::ForestConfig config_;
  ForestBatch batch_;
  NumpyBatch buffers_;
  InfoStrings strings_;
  bool copy_;
  py::object observation_view_;
  std::vector<int> actions_;  // this episode's, for render(); reserved for max_steps
  std::unique_ptr<render::RasterBackend> backend_;
};

// ---- VectorForestEnv --------------------------------------------------------------------------

class PyVectorForestEnv {
 public:
  PyVectorForestEnv(py::handle config, std::size_t n, py::handle seeds, const std::string& reward,
                    int threads, bool copy)
      : config_(config_argument(config)),
        n_(checked_count(n)),
        batch_(config_, initial_seeds(seeds, n), reward_kind_from_name(reward), true),
        buffers_(n, config_.observation_size()),
        strings_(config_),
        pool_(checked_threads(threads, n)),
        copy_(copy) {}

  py::tuple reset(py::handle seed, py::handle options) {
    check_options(options, "reset");
    std::vector<std::optional<std::uint64_t>> seeds(n_);
    if (py::hasattr(seed, "__iter__")) {
      const std::vector<std::uint64_t> list = seed_list(seed, n_, "seed");
      for (std::size_t i = 0; i < n_; ++i) seeds[i] = list[i];
    } else if (!seed.is_none()) {
      const std::uint64_t first = seed_argument(seed, "seed");
      if (first > UINT64_MAX - (n_ - 1))
        throw py::value_error("seed: seed + n - 1 must stay below 2**64");
      for (std::size_t i = 0; i < n_; ++i) seeds[i] = first + i;  // as Gymnasium: seed + i
    }
    batch_.reset(seeds, buffers_.out);
    buffers_.refresh_strings(strings_);
    return py::make_tuple(buffers_.hand_out(buffers_.observations, copy_),
                          buffers_.vector_info(copy_));
  }

  py::tuple step(py::handle actions) {
    const IntArray a = actions_argument(actions, n_, "actions");
    const std::int64_t* data = a.data();
    batch_.check_actions(data);
    {
      py::gil_scoped_release release;
      pool_.run(n_, [&](std::size_t begin, std::size_t end) {
        batch_.step(data, buffers_.out, begin, end);
      });
    }
    buffers_.refresh_strings(strings_);
    return py::make_tuple(
        buffers_.hand_out(buffers_.observations, copy_), buffers_.hand_out(buffers_.rewards, copy_),
        buffers_.hand_out(buffers_.terminated, copy_), buffers_.hand_out(buffers_.truncated, copy_),
        buffers_.vector_info(copy_));
  }

  std::size_t num_envs() const { return n_; }
  int threads() const { return pool_.threads(); }
  const forest::ForestConfig& config() const { return config_; }
  py::list action_labels() const { return strings_.action_labels(); }

 private:
  static std::size_t checked_count(std::size_t n) {
    if (n == 0) throw py::value_error("n: a vector environment needs at least 1 environment");
    return n;
  }
  static int checked_threads(int threads, std::size_t n) {
    if (threads < 1) throw py::value_error("threads: must be at least 1");
    return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), n));
  }
  static std::vector<std::uint64_t> initial_seeds(py::handle seeds, std::size_t n) {
    if (!seeds.is_none()) return seed_list(seeds, n, "seeds");
    std::vector<std::uint64_t> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = i;
    return out;
  }
  forest::ForestConfig config_;
  std::size_t n_;
  ForestBatch batch_;
  NumpyBatch buffers_;
  InfoStrings strings_;
  StepPool pool_;
  bool copy_;
};

}  // namespace

py::array rgb_array(const render::Image& image) {
  py::array_t<std::uint8_t> out({static_cast<std::size_t>(image.height),
                                 static_cast<std::size_t>(image.width), std::size_t{3}});
  std::uint8_t* dst = out.mutable_data();
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c) dst[3 * p + c] = image.rgba[4 * p + c];
  return out;
}

void bind_envs(py::module_& m) {
  py::class_<PyForestEnv>(m, "ForestEnvCore",
                          "One drone-forest episode at a time (the C++ side of ForestEnv).")
      .def(py::init<py::handle, const std::string&, bool>(), py::arg("config"),
           py::arg("reward") = "ppo", py::arg("copy") = true)
      .def("reset", &PyForestEnv::reset, py::arg("seed") = py::none(),
           py::arg("options") = py::none())
      .def("step", &PyForestEnv::step, py::arg("action"))
      .def("render", &PyForestEnv::render, py::arg("width") = 0, py::arg("height") = 0)
      .def("trees", &PyForestEnv::trees)
      .def_property_readonly("config",
                             [](const PyForestEnv& e) { return config_to_python(e.config()); })
      .def_property_readonly("observation_size",
                             [](const PyForestEnv& e) { return e.config().observation_size(); })
      .def_property_readonly("action_labels", &PyForestEnv::action_labels)
      .def_property_readonly("episode_actions", &PyForestEnv::episode_actions);

  py::class_<PyVectorForestEnv>(m, "VectorForestEnvCore",
                                "n drone-forest environments stepped as one batch.")
      .def(py::init<py::handle, std::size_t, py::handle, const std::string&, int, bool>(),
           py::arg("config"), py::arg("n"), py::arg("seeds") = py::none(),
           py::arg("reward") = "ppo", py::arg("threads") = 1, py::arg("copy") = true)
      .def("reset", &PyVectorForestEnv::reset, py::arg("seed") = py::none(),
           py::arg("options") = py::none())
      .def("step", &PyVectorForestEnv::step, py::arg("actions"))
      .def_property_readonly("num_envs", &PyVectorForestEnv::num_envs)
      .def_property_readonly("threads", &PyVectorForestEnv::threads)
      .def_property_readonly(
          "config", [](const PyVectorForestEnv& e) { return config_to_python(e.config()); })
      .def_property_readonly(
          "observation_size",
          [](const PyVectorForestEnv& e) { return e.config().observation_size(); })
      .def_property_readonly("action_labels", &PyVectorForestEnv::action_labels);
}

}  // namespace tpgx::python
