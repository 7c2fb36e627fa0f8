#pragma once
// A small persistent pool for the vector environment's batched step: `threads - 1` workers and
// the calling thread each run one contiguous slice of [0, n). Workers sleep on a condition
// variable between batches (a batch is tens of microseconds, so thread creation per batch would
// cost more than the work). The task must not throw: the caller validates every input first.
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tpgx::python {

class StepPool {
 public:
  using Task = std::function<void(std::size_t begin, std::size_t end)>;

  explicit StepPool(int threads);
  ~StepPool();
  StepPool(const StepPool&) = delete;
  StepPool& operator=(const StepPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // Runs task over [0, n) split into threads() slices; returns when every slice is done.
  void run(std::size_t n, const Task& task);

 private:
  void work(std::size_t slot);
  std::pair<std::size_t, std::size_t> slice(std::size_t slot) const;

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const Task* task_ = nullptr;
  std::size_t n_ = 0;
  std::uint64_t generation_ = 0;  // incremented per batch; workers run each generation once
  std::size_t pending_ = 0;       // workers still running the current batch
  bool stop_ = false;
};

}  // namespace tpgx::python
