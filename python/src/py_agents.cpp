// TPG agents and PPO models from Python. Every document returned is the project's own JSON (the
// CLI's: trace_to_json, why_to_json, stats_to_json, eval_summary_to_json) converted to Python
// objects, and every decision is the engine's (tpg::decide, ppo::greedy_policy).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "core/env/env_config.hpp"
#include "core/ppo/model.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/train/agent_loading.hpp"
#include "core/train/forest_task.hpp"
#include "core/util/json_config.hpp"
#include "explain/attribution.hpp"
#include "explain/episode.hpp"
#include "explain/importance.hpp"
#include "explain/stats.hpp"
#include "explain/trace.hpp"
#include "explain/trace_json.hpp"
#include "explain/why_document.hpp"
#include "python/src/bindings.hpp"
#include "python/src/py_convert.hpp"

namespace tpgx::python {
namespace {

// The CLI's `eval --json` document without its "agent" and "env" fields (the CLI's argument
// strings); "seeds" is [first, last] as there.
py::object evaluation(const forest::ForestConfig& config, const SeedRange& seeds,
                      const train::PolicyFactory& policy, int threads) {
  if (threads < 1) throw py::value_error("threads: must be at least 1");
  train::EvalSummary summary;
  {
    py::gil_scoped_release release;
    summary = train::evaluate(config, seeds.first, seeds.last, policy, threads);
  }
  nlohmann::json doc = train::eval_summary_to_json(summary);
  doc["seeds"] = {seeds.first, seeds.last};
  return json_to_python(doc);
}

// Decisions of `policy` on every row of `observations` (m x width), GIL released.
py::array_t<std::int64_t> decide_rows(const DoubleArray& observations, int width,
                                      const train::PolicyFactory& make_policy) {
  const std::size_t m = static_cast<std::size_t>(observations.shape(0));
  py::array_t<std::int64_t> actions(m);
  std::int64_t* out = actions.mutable_data();
  const double* rows = observations.data();
  py::gil_scoped_release release;
  const train::Policy policy = make_policy();
  for (std::size_t i = 0; i < m; ++i) out[i] = policy(rows + i * static_cast<std::size_t>(width));
  return actions;
}

std::uint32_t root_argument(py::handle root) {
  const std::int64_t r = integer_argument(root, "root");
  if (r < 0 || r > UINT32_MAX) throw py::value_error("root: must be a root index >= 0");
  return static_cast<std::uint32_t>(r);
}

// ---- Agent ------------------------------------------------------------------------------------

class PyAgent {
 public:
  explicit PyAgent(tpg::Agent agent)
      : agent_(std::move(agent)),
        compiled_(tpg::compile_agent(agent_)),
        hash_(tpg::agent_hash(agent_)),
        state_(compiled_) {}

  static PyAgent load(py::handle path) {
    return PyAgent(train::load_forest_agent(path_argument(path, "path")));
  }
  static PyAgent import_gegelati(py::handle path) {
    return PyAgent(train::import_gegelati_forest_agent(path_argument(path, "path")));
  }

  int act(py::handle observation, py::handle root) {
    const tpg::VertexRef r = explain::root_vertex(agent_, root_argument(root));
    const DoubleArray obs =
        observation_argument(observation, agent_.observation_size, false, "observation");
    return tpg::decide(compiled_, state_, r, obs.data()).action_id;
  }

  py::array_t<std::int64_t> act_batch(py::handle observations, py::handle root) const {
    const std::uint32_t index = root_argument(root);
    explain::root_vertex(agent_, index);  // checks the index
    const DoubleArray obs =
        observation_argument(observations, agent_.observation_size, true, "observations");
    return decide_rows(obs, agent_.observation_size, train::agent_policy(agent_, index));
  }

  py::object trace(py::handle config, py::handle seed, py::handle root, py::handle path) const {
    const forest::ForestConfig c = config_argument(config);
    const std::uint64_t s = seed_argument(seed, "seed");
    const std::uint32_t r = root_argument(root);
    explain::EpisodeTrace t;
    {
      py::gil_scoped_release release;
      t = explain::trace_episode(agent_, compiled_, hash_, c, s, r);
    }
    if (!path.is_none()) explain::save_trace(t, path_argument(path, "path"));
    return json_to_python(explain::trace_to_json(t));
  }

  // As `tpg-explain why TRACE AGENT --json`: the trace is a dict from trace() or a trace file.
  py::object why(py::handle trace, py::handle step, std::size_t fragile, bool fidelity) const {
    const explain::EpisodeTrace t = trace_from_python(trace);
    if (t.agent_hash != hash_)
      throw ConfigError("trace: recorded by agent " + t.agent_hash + ", not this agent (" + hash_ +
                        ")");
    if (t.steps.empty()) throw ConfigError("trace: the trace has no step");
    const std::vector<explain::FragileStep> fragile_list = explain::fragile_steps(t, fragile);
    std::size_t k = 0;
    if (!step.is_none()) {
      const std::int64_t s = integer_argument(step, "step");
      if (s < 0) throw py::value_error("step: must be >= 0");
      k = static_cast<std::size_t>(s);
    } else if (!fragile_list.empty()) {
      k = fragile_list.front().step;
    }
    explain::StepExplanation e;
    std::vector<explain::FidelityRow> rows;
    {
      py::gil_scoped_release release;
      e = explain::explain_step(&agent_, t, k);
      if (fidelity) rows = explain::fidelity_check(compiled_, t, 3, {});
    }
    nlohmann::ordered_json doc;
    {
      py::gil_scoped_release release;
      doc = explain::why_document(&agent_, t, e, fragile_list, rows).json;
    }
    return json_to_python(doc);
  }

  py::object evaluate(py::handle config, py::handle seeds, py::handle root, int threads) const {
    const forest::ForestConfig c = config_argument(config);
    const std::uint32_t r = root_argument(root);
    explain::root_vertex(agent_, r);
    explain::check_agent_fits(agent_, c);
    return evaluation(c, seed_range_argument(seeds), train::agent_policy(agent_, r), threads);
  }

  py::object stats(py::handle config, py::handle seeds, py::handle root) const {
    const forest::ForestConfig c = config_argument(config);
    const SeedRange range = seed_range_argument(seeds);
    const std::uint32_t r = root_argument(root);
    explain::UsageStats s;
    {
      py::gil_scoped_release release;
      s = explain::collect_stats(agent_, c, range, r);
      // As `tpg-explain stats` gives it by default: with the global beam importance.
      s.importance = explain::collect_importance(agent_, c, range, r);
    }
    return json_to_python(explain::stats_to_json(agent_, s));
  }

  const tpg::Agent& agent() const { return agent_; }
  const std::string& hash() const { return hash_; }

 private:
  tpg::Agent agent_;
  tpg::CompiledAgent compiled_;
  std::string hash_;
  tpg::DecisionState state_;  // act()'s, used with the GIL held
};

// ---- PpoModel ---------------------------------------------------------------------------------

class PyPpoModel {
 public:
  explicit PyPpoModel(ppo::PpoModel model)
      : model_(std::make_unique<ppo::PpoModel>(std::move(model))),
        make_policy_(ppo::greedy_policy(*model_)),
        policy_(make_policy_()) {}

  static PyPpoModel load(py::handle path) {
    return PyPpoModel(ppo::load_model(path_argument(path, "path")));
  }

  int observation_size() const { return model_->policy.inputs(); }
  int nb_actions() const { return model_->policy.outputs(); }

  int act(py::handle observation) const {
    const DoubleArray obs =
        observation_argument(observation, observation_size(), false, "observation");
    return policy_(obs.data());
  }
  py::array_t<std::int64_t> act_batch(py::handle observations) const {
    const DoubleArray obs =
        observation_argument(observations, observation_size(), true, "observations");
    return decide_rows(obs, observation_size(), make_policy_);
  }
  py::object evaluate(py::handle config, py::handle seeds, int threads) const {
    const forest::ForestConfig c = config_argument(config);
    if (c.observation_size() != observation_size() || c.nb_actions < nb_actions())
      throw ConfigError("config: the model reads " + std::to_string(observation_size()) +
                        " inputs and chooses among " + std::to_string(nb_actions()) +
                        " actions, the environment has " + std::to_string(c.observation_size()) +
                        " inputs and " + std::to_string(c.nb_actions) + " actions");
    return evaluation(c, seed_range_argument(seeds), make_policy_, threads);
  }
  const ppo::PpoModel& model() const { return *model_; }

 private:
  std::unique_ptr<ppo::PpoModel> model_;  // PpoModel has no default state
  train::PolicyFactory make_policy_;
  train::Policy policy_;  // act()'s, used with the GIL held
};

}  // namespace

void bind_agents(py::module_& m) {
  py::class_<PyAgent>(m, "Agent",
                      "A TPG agent: decisions, traces, explanations and the study's metrics.")
      .def_static("load", &PyAgent::load, py::arg("path"),
                  "An agent file (.json) or a GEGELATI .dot file (actions labelled as the "
                  "forest's).")
      .def_static("import_gegelati", &PyAgent::import_gegelati, py::arg("dot_path"),
                  "A GEGELATI 1.4.0 .dot agent.")
      .def("act", &PyAgent::act, py::arg("observation"), py::arg("root") = 0,
           "The action chosen on one observation (observation_size values), from root index "
           "`root`.")
      .def("act_batch", &PyAgent::act_batch, py::arg("observations"), py::arg("root") = 0,
           "The actions chosen on every row of an (m, observation_size) array (int64, m).")
      .def("trace", &PyAgent::trace, py::arg("config"), py::arg("seed"), py::arg("root") = 0,
           py::arg("path") = py::none(),
           "The decision trace of one episode as a dict (docs/trace-format.md); also written "
           "to `path` when given.")
      .def("why", &PyAgent::why, py::arg("trace"), py::arg("step") = py::none(),
           py::arg("fragile") = 10, py::arg("fidelity") = false,
           "The why document of one step of a trace (dict or file); default step: the most "
           "fragile.")
      .def("evaluate", &PyAgent::evaluate, py::arg("config"), py::arg("seeds") = "0..99",
           py::arg("root") = 0, py::arg("threads") = 1,
           "The study's metrics over a seed range (the `eval --json` document).")
      .def("stats", &PyAgent::stats, py::arg("config"), py::arg("seeds") = "0..99",
           py::arg("root") = 0, "The usage statistics document (`stats --json`).")
      .def("to_dict",
           [](const PyAgent& a) { return json_to_python(tpg::agent_to_json(a.agent())); })
      .def_property_readonly("hash", &PyAgent::hash)
      .def_property_readonly("observation_size",
                             [](const PyAgent& a) { return a.agent().observation_size; })
      .def_property_readonly("roots",
                             [](const PyAgent& a) {
                               std::vector<std::string> names;
                               for (const tpg::VertexRef& r : a.agent().roots)
                                 names.push_back(explain::vertex_name(r));
                               return names;
                             })
      .def_property_readonly("n_teams", [](const PyAgent& a) { return a.agent().teams.size(); })
      .def_property_readonly("n_programs",
                             [](const PyAgent& a) { return a.agent().programs.size(); })
      .def_property_readonly("action_ids", [](const PyAgent& a) {
        std::vector<int> ids;
        for (const tpg::ActionVertex& v : a.agent().actions) ids.push_back(v.id);
        return ids;
      });

  py::class_<PyPpoModel>(m, "PpoModel", "A trained PPO model: greedy decisions and metrics.")
      .def_static("load", &PyPpoModel::load, py::arg("path"))
      .def("act", &PyPpoModel::act, py::arg("observation"),
           "The greedy (argmax) action on one observation.")
      .def("act_batch", &PyPpoModel::act_batch, py::arg("observations"))
      .def("evaluate", &PyPpoModel::evaluate, py::arg("config"), py::arg("seeds") = "0..99",
           py::arg("threads") = 1)
      .def_property_readonly("observation_size", &PyPpoModel::observation_size)
      .def_property_readonly("nb_actions", &PyPpoModel::nb_actions)
      .def_property_readonly("steps_trained",
                             [](const PyPpoModel& p) { return p.model().steps_trained; })
      .def_property_readonly("seed", [](const PyPpoModel& p) { return p.model().seed; })
      .def_property_readonly("env", [](const PyPpoModel& p) {
        return json_to_python(env::env_config_to_json(p.model().env));
      });
}

}  // namespace tpgx::python
