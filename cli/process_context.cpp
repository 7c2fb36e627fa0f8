#include "cli/process_context.hpp"

namespace tpgx::cli {
namespace {
const dist::MpiSession* g_session = nullptr;
}

const dist::MpiSession& mpi_session() {
  static const dist::MpiSession alone_if_unset(false);
  return g_session ? *g_session : alone_if_unset;
}

void set_mpi_session(const dist::MpiSession* session) { g_session = session; }

}  // namespace tpgx::cli
