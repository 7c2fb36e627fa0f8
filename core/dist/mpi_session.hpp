#pragma once
// The process's place in an Open MPI job (docs/distributed.md). MPI is started only when the
// process was launched by mpirun/srun (their environment variables say so), so a plain
// `tpg-explain train` behaves exactly as a build without MPI. Calls into MPI happen from the
// main thread only (MPI_THREAD_FUNNELED).
#include <memory>
#include <string>

#include "core/tpg/evolution/job_distribution.hpp"

namespace tpgx::dist {

// True when this build has MPI and the process was started by an MPI launcher.
bool launched_by_mpi();

class MpiSession {
 public:
  // Starts MPI when `join` and launched_by_mpi(); otherwise a session of one process that does
  // nothing.
  explicit MpiSession(bool join = true);
  ~MpiSession();  // MPI_Finalize
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool active() const { return active_; }

  // Collective: every process says whether its setup succeeded; if any failed, every process
  // gets the first failing process's message (by rank) to report, so no process waits forever
  // for one that stopped. Returns "" when all succeeded.
  std::string agree(const std::string& my_error) const;
  // Collective: true on every process when `flag` is true on any (e.g. a stop request that
  // reached some processes first: all stop after the same generation).
  bool any(bool flag) const;
  // Ends every process of the job at once (after a failure that not all processes see).
  [[noreturn]] void abort(int status) const;

  // The trainer's job distribution over this session's processes (null when alone).
  std::shared_ptr<tpg::JobDistribution> distribution() const;

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

}  // namespace tpgx::dist
