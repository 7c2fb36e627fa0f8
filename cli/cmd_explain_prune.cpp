// `prune`: smaller agents that provably decide the same (explain/prune.hpp, docs/pruning.md).
#include <iostream>

#include "cli/agent_input.hpp"
#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "cli/output_path.hpp"
#include "core/env/env_config.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/util/json_config.hpp"
#include "explain/prune.hpp"

namespace tpgx::cli {
namespace {

struct PruneOptions {
  std::string agent, output, tier = "exact", env, corpus = "0..99", verify = "100..199";
  int root = 0;
  bool force = false, json = false;
};

int run_prune(const PruneOptions& o) {
  refuse_output_over_input(o.output, {o.agent, o.env});
  const tpg::Agent agent = load_agent_argument(o.agent);
  explain::PruneResult result;
  if (o.tier == "exact") {
    result = explain::prune_exact(agent);
  } else {
    if (o.env.empty()) throw tpgx::ConfigError("--env: required for --tier verified");
    const env::EnvConfig env = env::load_env_config(o.env);
    const auto corpus = parse_seed_range(o.corpus, "--corpus-seeds");
    const auto verify = parse_seed_range(o.verify, "--verify-seeds");
    if (!(corpus.last < verify.first || verify.last < corpus.first))
      throw tpgx::ConfigError(
          "--verify-seeds: must not overlap --corpus-seeds (verification needs unseen episodes)");
    if (o.root < 0) throw tpgx::ConfigError("--root: must be >= 0");
    result =
        explain::prune_verified(agent, env, corpus, verify, static_cast<std::uint32_t>(o.root));
  }
  const bool failed = result.verification && result.verification->divergence.has_value();
  if (o.json) {
    std::cout << explain::prune_report_json(result, tpg::agent_hash(agent)).dump(1) << "\n";
  } else {
    std::cout << explain::prune_report_text(result);
  }
  if (failed && !o.force) {
    std::cerr
        << "not written: the pruned agent decides differently (use --force to write it anyway)\n";
    return kFailure;
  }
  tpg::save_agent(result.agent, o.output);
  std::cerr << "wrote " << o.output << (failed ? " (forced despite the divergence)" : "") << "\n";
  return kOk;
}

void register_prune_commands(CLI::App& app, Registry& registry) {
  auto o = std::make_shared<PruneOptions>();
  CLI::App* c = registry.add(app, "prune",
                             "Remove what never matters, with proof (exact) or replay verification",
                             [o] { return run_prune(*o); });
  c->add_option("AGENT", o->agent, "agent JSON or GEGELATI .dot file")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output", o->output, "pruned agent file to write")->required();
  c->add_option("--tier", o->tier, "exact (default) or verified")
      ->check(CLI::IsMember({"exact", "verified"}));
  c->add_option("--env", o->env, "environment config (tier verified)")->check(CLI::ExistingFile);
  c->add_option("--corpus-seeds", o->corpus,
                "episodes whose never-winning edges are removed (default 0..99)");
  c->add_option("--verify-seeds", o->verify,
                "separate episodes replayed side by side (default 100..199)");
  c->add_option("--root", o->root, "root index (tier verified; default 0)")
      ->check(integer_in(0, 2147483647));
  c->add_flag("--force", o->force,
              "write the pruned agent even if verification found a divergence");
  c->add_flag("--json", o->json, "the prune report as JSON");
}

const CommandRegistrar kPruneCommands(50, register_prune_commands);

}  // namespace
}  // namespace tpgx::cli
