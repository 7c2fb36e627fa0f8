// `codegen`: an agent as a self-contained C99 library for a flight controller, with its size,
// its worst-case cost and, on request, proof by replay that it decides as the engine does
// (codegen/, docs/codegen.md).
#include <iostream>
#include <memory>

#include "cli/agent_input.hpp"
#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "codegen/c_library.hpp"
#include "codegen/cost.hpp"
#include "codegen/prepare.hpp"
#include "codegen/report.hpp"
#include "codegen/toolchain.hpp"
#include "codegen/verify.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/csv.hpp"
#include "core/util/json_config.hpp"
#include "core/util/seed_range.hpp"

namespace tpgx::cli {
namespace {

struct CodegenArgs {
  std::string agent, output, name = "tpg", prune = "none", verify, verify_episodes, env;
  std::string cc = "cc", arm_gcc = "arm-none-eabi-gcc";
  int root = 0;
  bool all_roots = false, path = false, single = false, json = false;
};

std::vector<std::uint32_t> chosen_roots(const tpg::Agent& agent, const CodegenArgs& a) {
  std::vector<std::uint32_t> roots;
  if (a.all_roots) {
    for (std::uint32_t r = 0; r < agent.roots.size(); ++r) roots.push_back(r);
  } else {
    if (a.root < 0) throw ConfigError("--root: must be >= 0");
    roots.push_back(static_cast<std::uint32_t>(a.root));
  }
  return roots;
}

int run_codegen(const CodegenArgs& a) {
  if (!a.verify.empty() && !a.verify_episodes.empty())
    throw ConfigError("--verify and --verify-episodes: give one of them");
  if (!a.verify_episodes.empty() && a.env.empty())
    throw ConfigError("--env: required with --verify-episodes");
  const tpg::Agent agent = load_agent_argument(a.agent);
  const std::vector<std::uint32_t> roots = chosen_roots(agent, a);
  const codegen::PreparedAgent prepared = codegen::prepare_agent(agent, roots, a.prune == "exact");
  const std::string source_hash = tpg::agent_hash(agent);

  codegen::CodegenOptions options;
  options.prefix = a.name;
  options.roots = prepared.roots;
  options.all_roots = a.all_roots;
  options.path = a.path;
  options.precision = a.single ? codegen::Precision::kFloat : codegen::Precision::kDouble;
  options.agent_hash = tpg::agent_hash(prepared.agent);
  if (prepared.pruned) {
    options.origin = "the exact tier of `tpg-explain prune` applied to what roots";
    for (std::uint32_t r : roots) options.origin += " " + std::to_string(r);
    options.origin += " of agent " + source_hash + " reach (" + a.name + "_agent.json)";
  }
  codegen::GeneratedLibrary library = codegen::generate_c_library(prepared.agent, options);
  if (prepared.pruned)
    library.files.push_back({a.name + "_agent.json", tpg::agent_file_text(prepared.agent)});

  codegen::CodegenReport report;
  report.source_agent_hash = source_hash;
  report.prepared = &prepared;
  report.library = &library;
  report.worst = codegen::worst_case(library);
  report.cortex_m4_compiler = a.arm_gcc;
  if (a.arm_gcc != "none") report.cortex_m4 = codegen::build_for_cortex_m4(library, a.arm_gcc);

  if (!a.verify.empty() || !a.verify_episodes.empty()) {
    if (!codegen::program_available(a.cc))
      throw ConfigError("--cc: " + a.cc + " is not an executable or not in PATH");
    std::function<ObservationTable(std::size_t)> observations;
    if (!a.verify.empty()) {
      auto table = std::make_shared<ObservationTable>(
          read_observation_csv(a.verify, static_cast<std::size_t>(agent.observation_size)));
      report.verified_on = a.verify + " (" + std::to_string(table->rows()) + " observations)";
      observations = [table](std::size_t) { return *table; };
    } else {
      const SeedRange seeds = parse_seed_range(a.verify_episodes, "--verify-episodes");
      const forest::ForestConfig config = forest::load_forest_config(a.env);
      report.verified_on = "the traced episodes " + a.verify_episodes + " of " + a.env;
      observations = [&, seeds, config](std::size_t k) {
        if (roots.size() > 1)
          std::cerr << "verifying root " << k + 1 << " of " << roots.size() << "\n";
        return codegen::episode_observations(agent, config, seeds, roots[k]);
      };
    }
    report.verification =
        codegen::verify_library(library, agent, roots, prepared.agent, observations, a.cc);
  }

  if (a.json)
    std::cout << codegen::codegen_report_json(report).dump(1) << "\n";
  else
    std::cout << codegen::codegen_report_text(report);
  const bool differs = report.verification && !report.verification->identical();
  if (differs && options.precision == codegen::Precision::kDouble) {
    std::cerr << "not written: the generated code decides differently from the engine\n";
    return kFailure;
  }
  write_directory_atomic(a.output, [&library](const std::filesystem::path& dir) {
    for (const codegen::GeneratedFile& f : library.files)
      write_file_atomic(dir / f.name, f.content);
  });
  std::cerr << "wrote " << a.output << "\n";
  return kOk;
}

void register_codegen_commands(CLI::App& app, Registry& registry) {
  auto a = std::make_shared<CodegenArgs>();
  CLI::App* c = registry.add(app, "codegen",
                             "Write an agent as a self-contained C99 library (flight controllers)",
                             [a] { return run_codegen(*a); });
  c->add_option("AGENT", a->agent, "agent JSON or GEGELATI .dot file")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output", a->output, "folder to write (replaced as a whole)")->required();
  auto* root = c->add_option("--root", a->root, "root index to emit (default 0)")
                   ->check(integer_in(0, 2147483647));
  c->add_flag("--all-roots", a->all_roots,
              "every root, in root order (PREFIX_NUM_ROOTS, PREFIX_decide_root)")
      ->excludes(root);
  c->add_option("--name", a->name, "PREFIX of the files and functions (default tpg)");
  c->add_flag("--path", a->path, "also PREFIX_decide_path: the visited vertex ids");
  c->add_flag("--float", a->single,
              "single-precision arithmetic (Cortex-M4 FPU); may decide differently");
  c->add_option("--prune", a->prune, "none (default) or exact: emit the pruned agent")
      ->check(CLI::IsMember({"none", "exact"}));
  c->add_option("--verify", a->verify,
                "observation CSV: compile with --cc and compare with the engine")
      ->check(CLI::ExistingFile);
  c->add_option("--verify-episodes", a->verify_episodes,
                "seeds A..B: compare on the observations of these traced episodes (--env)");
  c->add_option("--env", a->env, "environment config (with --verify-episodes)")
      ->check(CLI::ExistingFile);
  c->add_option("--cc", a->cc, "host C compiler for verification (default cc)");
  c->add_option("--arm-gcc", a->arm_gcc,
                "Cortex-M4 compiler for the size report (default arm-none-eabi-gcc; none: skip)");
  c->add_flag("--json", a->json, "the report as JSON (docs/codegen.md)");
}

const CommandRegistrar kCodegenCommands(55, register_codegen_commands);

}  // namespace
}  // namespace tpgx::cli
