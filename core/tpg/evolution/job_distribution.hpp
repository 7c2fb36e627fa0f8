#pragma once
// Where a generation's evaluation jobs run. Alone, a process runs every job on its threads. In a
// job of several processes (core/dist: Open MPI), every process holds the same population and
// the same hash-derived random streams, runs its share of the jobs, and then learns every
// process's results, in job order, so that mutation stays identical everywhere and the agent is
// the same at any process count. The trainer sees only this interface.
#include <cstddef>
#include <string>
#include <vector>

namespace tpgx::tpg {

class JobDistribution {
 public:
  virtual ~JobDistribution() = default;
  virtual int rank() const = 0;  // this process, 0..size()-1
  virtual int size() const = 0;  // processes taking part
  // Job `job` of a list is run by process owner(job): a fixed interleaving, the same everywhere.
  int owner(std::size_t job) const {
    return static_cast<int>(job % static_cast<std::size_t>(size()));
  }
  // Collective: every process calls it with the same `results.size()`, having filled the entries
  // it owns; on return every entry holds its owner's bytes, on every process.
  virtual void share(std::vector<std::string>& results) = 0;
};

}  // namespace tpgx::tpg
