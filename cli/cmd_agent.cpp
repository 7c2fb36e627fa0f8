// Agent file commands: import (GEGELATI .dot -> JSON), export (JSON -> GEGELATI .dot), act
// (decisions on recorded observations) and bench act (decision throughput).
#include <algorithm>
#include <chrono>
#include <iostream>

#include "cli/agent_input.hpp"
#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "cli/output_path.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/gegelati_dot.hpp"
#include "core/tpg/gegelati_export.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/csv.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::cli {
namespace {

struct AgentOptions {
  std::string agent, output, format = "gegelati-dot", observations;
  int root = 0;
  bool all_roots = false, lossy = false;
  double seconds = 2.0;
};

std::vector<std::size_t> chosen_roots(const tpg::Agent& agent, const AgentOptions& o) {
  std::vector<std::size_t> roots;
  if (o.all_roots) {
    for (std::size_t r = 0; r < agent.roots.size(); ++r) roots.push_back(r);
  } else {
    if (o.root < 0 || static_cast<std::size_t>(o.root) >= agent.roots.size())
      throw tpgx::ConfigError("--root: " + std::to_string(o.root) +
                              " does not exist (the agent has " +
                              std::to_string(agent.roots.size()) + " roots)");
    roots.push_back(static_cast<std::size_t>(o.root));
  }
  return roots;
}

int run_import(const AgentOptions& o) {
  refuse_output_over_input(o.output, {o.agent});
  const tpg::Agent agent = load_agent_argument(o.agent);
  tpg::save_agent(agent, o.output);
  std::cerr << "imported " << o.agent << ": " << agent.teams.size() << " teams, "
            << agent.programs.size() << " programs, " << agent.roots.size() << " roots -> "
            << o.output << "\n";
  return kOk;
}

// The root of `exported` (a GEGELATI import of the export of `agent`) that is `root` of the agent:
// teams keep their index; a root action is the action vertex with the same id.
tpg::VertexRef exported_root(const tpg::Agent& agent, const tpg::Agent& exported,
                             tpg::VertexRef root) {
  if (root.is_team()) return root;
  for (std::uint32_t i = 0; i < exported.actions.size(); ++i)
    if (exported.actions[i].id == agent.actions[root.index].id)
      return tpg::VertexRef{tpg::VertexRef::kAction, i};
  throw std::logic_error("the exported file lost root action " +
                         std::to_string(agent.actions[root.index].id));
}

int run_export(const AgentOptions& o) {
  refuse_output_over_input(o.output, {o.agent});
  if (o.format != "gegelati-dot")
    throw tpgx::ConfigError("--format: only gegelati-dot is supported");
  const tpg::Agent agent = load_agent_argument(o.agent);
  tpg::GegelatiExport exported;
  try {
    exported = tpg::export_gegelati_dot(agent, {o.lossy});
  } catch (const tpg::GegelatiExportError& e) {
    throw tpgx::ConfigError(o.agent + ": cannot export exactly to GEGELATI 1.4.0: " + e.what());
  }
  const tpg::GegelatiExportChanges& c = exported.changes;
  if (!o.observations.empty()) {
    // Every root of the agent against the same root of the file as GEGELATI will read it.
    const ObservationTable obs =
        read_observation_csv(o.observations, static_cast<std::size_t>(agent.observation_size));
    tpg::GegelatiImportOptions io;
    io.nb_registers = agent.nb_registers;
    io.nb_constants = agent.nb_constants;
    io.observation_size = agent.observation_size;
    const tpg::Agent back = tpg::import_gegelati_dot_text(exported.text, o.output, io);
    const tpg::CompiledAgent ours = tpg::compile_agent(agent), theirs = tpg::compile_agent(back);
    tpg::DecisionState s1(ours), s2(theirs);
    std::size_t changed = 0, total = 0;
    for (const tpg::VertexRef& r : agent.roots) {
      const tpg::VertexRef r2 = exported_root(agent, back, r);
      for (std::size_t i = 0; i < obs.rows(); ++i, ++total)
        changed += tpg::decide(ours, s1, r, obs.row(i)).action_id !=
                   tpg::decide(theirs, s2, r2, obs.row(i)).action_id;
    }
    std::cerr << changed << " of " << total << " decisions (" << agent.roots.size() << " roots x "
              << obs.rows() << " observations of " << o.observations
              << ") change in the exported file\n";
  }
  write_file_atomic(o.output, exported.text);
  std::cerr << "wrote " << o.output << (c.exact() ? " (exact" : " (LOSSY");
  if (c.constants_rounded) std::cerr << "; " << c.constants_rounded << " constants rounded";
  if (c.effective_constant_reads)
    std::cerr << "; " << c.effective_constant_reads
              << " effective operands that read a constant now read a register";
  if (c.intron_constant_reads)
    std::cerr << "; " << c.intron_constant_reads
              << " intron operands that read a constant now read a register (no effect)";
  if (c.locations_reduced)
    std::cerr << "; " << c.locations_reduced
              << " locations reduced modulo their source (no effect)";
  std::cerr << ")\n";
  return kOk;
}

int run_act(const AgentOptions& o) {
  const tpg::Agent agent = load_agent_argument(o.agent);
  const ObservationTable obs =
      read_observation_csv(o.observations, static_cast<std::size_t>(agent.observation_size));
  const auto roots = chosen_roots(agent, o);
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  tpg::DecisionState state(compiled);
  std::string out = "root_index,obs_index,action_id,path_length\n";
  for (std::size_t r : roots)
    for (std::size_t i = 0; i < obs.rows(); ++i) {
      const tpg::Decision d = tpg::decide(compiled, state, agent.roots[r], obs.row(i));
      out += std::to_string(r) + "," + std::to_string(i) + "," + std::to_string(d.action_id) + "," +
             std::to_string(d.path_length) + "\n";
    }
  std::cout << out;
  return kOk;
}

// Decisions per second over every root team (bare action roots excluded: they decide nothing)
// and every observation, repeated for about `seconds`. Single thread.
int run_bench_act(const AgentOptions& o) {
  const tpg::Agent agent = load_agent_argument(o.agent);
  const ObservationTable obs =
      read_observation_csv(o.observations, static_cast<std::size_t>(agent.observation_size));
  std::vector<tpg::VertexRef> roots;
  for (const tpg::VertexRef& r : agent.roots)
    if (r.is_team()) roots.push_back(r);
  if (roots.empty()) throw tpgx::ConfigError(o.agent + ": the agent has no root team");
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  tpg::DecisionState state(compiled);
  using clock = std::chrono::steady_clock;
  std::uint64_t decisions = 0, checksum = 0;
  std::vector<double> rates;
  const auto deadline = clock::now() + std::chrono::duration<double>(o.seconds);
  while (clock::now() < deadline || rates.size() < 3) {
    const auto start = clock::now();
    std::uint64_t round = 0;
    for (const tpg::VertexRef& r : roots)
      for (std::size_t i = 0; i < obs.rows(); ++i) {
        checksum +=
            static_cast<std::uint64_t>(tpg::decide(compiled, state, r, obs.row(i)).action_id);
        ++round;
      }
    const double s = std::chrono::duration<double>(clock::now() - start).count();
    rates.push_back(static_cast<double>(round) / s);
    decisions += round;
  }
  std::sort(rates.begin(), rates.end());
  const double median = rates[rates.size() / 2];
  std::cout << "root teams: " << roots.size() << ", observations: " << obs.rows()
            << ", rounds: " << rates.size() << ", decisions: " << decisions << " (checksum "
            << checksum << ")\n";
  std::cout << "decisions_per_second: " << static_cast<std::uint64_t>(median) << "\n";
  return kOk;
}

void register_agent_commands(CLI::App& app, Registry& registry) {
  auto o = std::make_shared<AgentOptions>();
  CLI::App* imp =
      registry.add(app, "import", "Import a GEGELATI .dot agent into a tpg-explain agent file",
                   [o] { return run_import(*o); });
  imp->add_option("FILE", o->agent, "GEGELATI .dot file")->required()->check(CLI::ExistingFile);
  imp->add_option("-o,--output", o->output, "agent JSON file to write")->required();

  CLI::App* exp = registry.add(app, "export", "Export an agent in GEGELATI's .dot format",
                               [o] { return run_export(*o); });
  exp->add_option("AGENT", o->agent, "agent JSON (or .dot) file")
      ->required()
      ->check(CLI::ExistingFile);
  exp->add_option("--format", o->format, "output format")->check(CLI::IsMember({"gegelati-dot"}));
  exp->add_option("-o,--output", o->output, "file to write")->required();
  exp->add_flag("--lossy", o->lossy,
                "write the file even where GEGELATI 1.4.0 cannot decide as the agent does "
                "(constants rounded to int32, effective constant reads made register reads)");
  exp->add_option("--check-observations", o->observations,
                  "count the decisions (every root x every row of this CSV) that differ between "
                  "the agent and the exported file")
      ->check(CLI::ExistingFile);

  CLI::App* act = registry.add(app, "act", "Run decisions on recorded observations (CSV out)",
                               [o] { return run_act(*o); });
  act->add_option("AGENT", o->agent, "agent JSON or GEGELATI .dot file")
      ->required()
      ->check(CLI::ExistingFile);
  act->add_option("--observations", o->observations, "CSV, one observation per line")
      ->required()
      ->check(CLI::ExistingFile);
  auto* root = act->add_option("--root", o->root, "root index (default 0)")
                   ->check(integer_in(0, 2147483647));
  act->add_flag("--all-roots", o->all_roots, "every root, in root order")->excludes(root);

  CLI::App* bench = app.get_subcommand("bench");
  CLI::App* bact = registry.add(*bench, "act", "Decisions per second on recorded observations",
                                [o] { return run_bench_act(*o); });
  bact->add_option("AGENT", o->agent, "agent JSON or GEGELATI .dot file")
      ->required()
      ->check(CLI::ExistingFile);
  bact->add_option("--observations", o->observations, "CSV, one observation per line")
      ->required()
      ->check(CLI::ExistingFile);
  bact->add_option("--seconds", o->seconds, "measuring time (default 2)");
}

const CommandRegistrar kAgentCommands(20, register_agent_commands);

}  // namespace
}  // namespace tpgx::cli
