#pragma once
// The one pool of worker threads behind every parallel loop of the project: the trainer's
// evaluations and validation, train::evaluate, PPO's rollout and minibatch halves, what-if
// rollouts. As Box2D v3 runs its solver through one parallel-for over the host's task system,
// each of these is a parallel_for (or, for PPO's two halves that wait for each other, a run)
// over one ThreadPool, so threads are made once per owner and a worker's exception always comes
// back to the caller, never std::terminate.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace tpgx {

class ThreadPool {
 public:
  // `threads` >= 1 in all: the calling thread and threads - 1 helper threads (started here,
  // asleep between tasks).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(helpers_.size()) + 1; }

  // Runs task(t) for every t in [0, n) at the same time, each on its own thread (t = 0 on the
  // calling one), so tasks may wait for each other; 1 <= n <= size(). Returns when all of them
  // have returned; if some threw, rethrows the exception of the lowest t.
  void run(int n, const std::function<void(int)>& task);

  // Runs job i for every i in [0, count), on at most min(size(), count) threads. make_worker(t)
  // is called once on each thread t and returns that thread's job runner (a callable taking the
  // job index, holding the thread's own state: an environment, registers); jobs are taken in
  // index order from a shared counter, so results must be stored by index.
  // Errors are what one thread running the jobs in order would give: once a job (or a
  // make_worker) throws, no further job starts, the ones under way finish, and the exception of
  // the lowest failing job index is rethrown (a make_worker failure counts before every job).
  template <class MakeWorker>
  void parallel_for(std::size_t count, MakeWorker&& make_worker);

 private:
  void helper_loop(int index);

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* task_ = nullptr;
  std::uint64_t round_ = 0;  // bumped for each run(), so a helper runs each task once
  int active_ = 0;           // how many threads take part in the current run()
  int pending_ = 0;          // helpers of the current run() still running
  std::vector<std::exception_ptr> errors_;
  bool quit_ = false;
};

template <class MakeWorker>
void ThreadPool::parallel_for(std::size_t count, MakeWorker&& make_worker) {
  if (count == 0) return;
  const int n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(size()), count));
  constexpr std::int64_t kBeforeJobs = -1;
  constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::max();
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::int64_t error_job = kNone;
  std::exception_ptr error;
  auto keep = [&](std::int64_t job, std::exception_ptr e) {
    const std::lock_guard<std::mutex> lock(error_mutex);
    if (job < error_job) {
      error_job = job;
      error = std::move(e);
    }
    failed.store(true, std::memory_order_relaxed);
  };
  run(n, [&](int thread) {
    std::int64_t current = kBeforeJobs;
    try {
      auto work = make_worker(thread);
      while (!failed.load(std::memory_order_relaxed)) {
        const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
        if (i >= count) break;
        current = static_cast<std::int64_t>(i);
        work(i);
      }
    } catch (...) {
      keep(current, std::current_exception());
    }
  });
  if (error) std::rethrow_exception(error);
}

}  // namespace tpgx
