#include "core/util/thread_pool.hpp"

#include <stdexcept>
#include <string>

namespace tpgx {

ThreadPool::ThreadPool(int threads) {
  if (threads < 1)
    throw std::invalid_argument("a thread pool needs at least 1 thread, not " +
                                std::to_string(threads));
  errors_.resize(static_cast<std::size_t>(threads));
  helpers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) helpers_.emplace_back([this, t] { helper_loop(t); });
}

ThreadPool::~ThreadPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void ThreadPool::run(int n, const std::function<void(int)>& task) {
  if (n < 1 || n > size())
    throw std::invalid_argument("ThreadPool::run: " + std::to_string(n) + " tasks for " +
                                std::to_string(size()) + " threads");
  for (std::exception_ptr& e : errors_) e = nullptr;
  if (n > 1) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      task_ = &task;
      active_ = n;
      pending_ = n - 1;
      ++round_;
    }
    wake_.notify_all();
  }
  try {
    task(0);
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  if (n > 1) {
    // Wait for the helpers even when task 0 threw: they use the caller's stack.
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
    task_ = nullptr;
  }
  for (int t = 0; t < n; ++t)
    if (errors_[static_cast<std::size_t>(t)])
      std::rethrow_exception(errors_[static_cast<std::size_t>(t)]);
}

void ThreadPool::helper_loop(int index) {
  std::uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return quit_ || (round_ != seen && index < active_); });
    if (quit_) return;
    seen = round_;
    const std::function<void(int)>* task = task_;
    lock.unlock();
    std::exception_ptr error;
    try {
      (*task)(index);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    errors_[static_cast<std::size_t>(index)] = error;
    if (--pending_ == 0) done_.notify_all();
  }
}

}  // namespace tpgx
