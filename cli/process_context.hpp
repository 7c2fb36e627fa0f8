#pragma once
// What main() knows about the process that commands may need: its place in an MPI job.
#include "core/dist/mpi_session.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::cli {

// The session main() started (one process when not launched by mpirun).
const dist::MpiSession& mpi_session();
void set_mpi_session(const dist::MpiSession* session);
// Rank 0 alone prints progress and writes files; the others compute the same thing silently.
inline bool is_lead_process() { return mpi_session().rank() == 0; }

// An error every process of an MPI job agreed on (MpiSession::agree): only rank 0 reports it.
class AgreedError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

}  // namespace tpgx::cli
