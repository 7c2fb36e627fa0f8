#include "python/src/step_pool.hpp"

namespace tpgx::python {

StepPool::StepPool(int threads) {
  for (int t = 1; t < threads; ++t)
    workers_.emplace_back([this, t] { work(static_cast<std::size_t>(t)); });
}

StepPool::~StepPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

std::pair<std::size_t, std::size_t> StepPool::slice(std::size_t slot) const {
  const std::size_t parts = workers_.size() + 1;
  return {n_ * slot / parts, n_ * (slot + 1) / parts};
}

void StepPool::run(std::size_t n, const Task& task) {
  if (workers_.empty()) {
    task(0, n);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    n_ = n;
    pending_ = workers_.size();
    ++generation_;
  }
  wake_.notify_all();
  const auto [begin, end] = slice(0);
  task(begin, end);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  task_ = nullptr;
}

void StepPool::work(std::size_t slot) {
  std::uint64_t seen = 0;
  while (true) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    const Task* task = task_;
    const auto [begin, end] = slice(slot);
    lock.unlock();
    (*task)(begin, end);
    lock.lock();
    if (--pending_ == 0) done_.notify_one();
  }
}

}  // namespace tpgx::python
