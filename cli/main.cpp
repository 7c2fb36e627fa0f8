// tpg-explain: train Tangled Program Graph agents on the drone forest and show why they act.
#include <iostream>
#include <sstream>
#include <string>

#include "cli/command.hpp"
#include "cli/process_context.hpp"
#include "core/util/memory_policy.hpp"

namespace {
std::string rank_prefix(const tpgx::dist::MpiSession& session) {
  return session.size() > 1 ? "rank " + std::to_string(session.rank()) + ": " : "";
}
}  // namespace

int main(int argc, char** argv) {
  using namespace tpgx::cli;
  tpgx::keep_freed_memory();
  // Under mpirun every process runs this same main(); only rank 0 speaks (process_context.hpp).
  const tpgx::dist::MpiSession session;
  set_mpi_session(&session);
  std::ostream silenced(nullptr);
  std::ostream& out = session.rank() == 0 ? std::cout : silenced;
  std::ostream& err = session.rank() == 0 ? std::cerr : silenced;
  CLI::App app{"tpg-explain: train TPG agents for the drone forest and explain every decision"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(TPGX_VERSION));
  Registry registry;
  register_forest_commands(app, registry);
  register_bench_commands(app, registry);
  register_all_commands(app, registry);

  // A bad command line on one process of an MPI job (each may have its own, `mpirun ... : ...`)
  // ends all of them, with that process's message said once.
  std::string parse_error;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e, out, err) == 0 ? kOk : kBadInput;  // --help
    std::ostringstream message;
    app.exit(e, message, message);
    parse_error = message.str();
    if (parse_error.empty()) parse_error = "bad command line\n";
  }
  if (const std::string agreed = session.agree(parse_error); !agreed.empty()) {
    err << agreed;
    return kBadInput;
  }
  // The chosen leaf subcommand (nested ones such as "bench sim" included).
  // (An index loop: clang 14 cannot compile libstdc++ 12's views::reverse.)
  for (std::size_t i = registry.entries.size(); i-- > 0;) {
    const auto& entry = registry.entries[i];
    if (!entry.app->parsed()) continue;
    try {
      return entry.run();
    } catch (const AgreedError& e) {
      err << "error: " << e.what() << "\n";  // every process has it: rank 0 says it
      return kBadInput;
    } catch (...) {
      const Failure failure = classify_failure(std::current_exception());
      std::cerr << rank_prefix(session) << "error: " << failure.message << "\n";
      // Alone in a job (the others are computing on): end them all rather than let them wait.
      if (session.size() > 1) session.abort(failure.status);
      return failure.status;
    }
  }
  std::cerr << app.help();
  return kBadInput;
}
