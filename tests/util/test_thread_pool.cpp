// The one thread pool: every job runs once at any size, a pool is reused across rounds, tasks of
// run() are truly concurrent, and a worker's exception comes back to the caller as the one a
// single thread would have thrown (lowest failing job), never std::terminate.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/util/json_config.hpp"
#include "core/util/thread_pool.hpp"

namespace tpgx {
namespace {

TEST(ThreadPool, RunsEveryJobOnceAtAnySize) {
  for (int threads : {1, 2, 3, 8}) {
    ThreadPool pool(threads);
    for (std::size_t count : {0u, 1u, 2u, 7u, 1000u}) {
      std::vector<std::atomic<int>> runs(count);
      std::set<int> workers;
      std::mutex m;
      pool.parallel_for(count, [&](int t) {
        {
          const std::lock_guard<std::mutex> lock(m);
          EXPECT_TRUE(workers.insert(t).second) << "make_worker called twice for thread " << t;
        }
        return [&](std::size_t i) { runs[i]++; };
      });
      for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << threads << " " << i;
      EXPECT_LE(workers.size(), std::min<std::size_t>(static_cast<std::size_t>(threads), count));
      for (int t : workers) EXPECT_LT(t, threads);
    }
  }
}

TEST(ThreadPool, IsReusedAcrossManyRounds) {
  ThreadPool pool(3);
  std::atomic<long> sum{0};
  for (int round = 0; round < 2000; ++round)
    pool.parallel_for(10, [&](int) { return [&](std::size_t i) { sum += long(i); }; });
  EXPECT_EQ(sum.load(), 2000L * 45);
}

TEST(ThreadPool, RunTasksAreConcurrent) {
  // Each task waits (with a deadline, so a wrong pool fails instead of hanging) until every task
  // has started: only possible if they run at the same time on distinct threads.
  ThreadPool pool(4);
  for (int n = 1; n <= 4; ++n) {
    std::atomic<int> started{0};
    std::atomic<int> met{0};
    std::set<std::thread::id> ids;
    std::mutex m;
    pool.run(n, [&](int) {
      {
        const std::lock_guard<std::mutex> lock(m);
        ids.insert(std::this_thread::get_id());
      }
      ++started;
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (started.load() < n && std::chrono::steady_clock::now() < deadline)
        std::this_thread::yield();
      if (started.load() == n) ++met;
    });
    EXPECT_EQ(met.load(), n);
    EXPECT_EQ(ids.size(), static_cast<std::size_t>(n));
  }
  EXPECT_THROW(pool.run(5, [](int) {}), std::invalid_argument);
  EXPECT_THROW(pool.run(0, [](int) {}), std::invalid_argument);
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
}

TEST(ThreadPool, AWorkersErrorIsTheOneASingleThreadGives) {
  // Jobs 37 and 500 fail; one thread going in order stops at 37, and so must every pool size.
  for (int threads : {1, 2, 4, 8}) {
    ThreadPool pool(threads);
    std::atomic<std::size_t> highest_started{0};
    try {
      pool.parallel_for(1000, [&](int) {
        return [&](std::size_t i) {
          std::size_t seen = highest_started.load();
          while (i > seen && !highest_started.compare_exchange_weak(seen, i)) {}
          if (i == 37 || i == 500)
            throw ConfigError("forest.json: field 'job': job " + std::to_string(i));
        };
      });
      ADD_FAILURE() << "no exception at " << threads << " threads";
    } catch (const ConfigError& e) {  // the type survives the trip back
      EXPECT_STREQ(e.what(), "forest.json: field 'job': job 37") << threads << " threads";
    }
    // No job starts after a failure is seen (a few under way may finish).
    if (threads == 1) {
      EXPECT_EQ(highest_started.load(), 37u);
    }
    EXPECT_LT(highest_started.load(), 1000u);
    // The pool still works afterwards.
    std::atomic<int> after{0};
    pool.parallel_for(5, [&](int) { return [&](std::size_t) { ++after; }; });
    EXPECT_EQ(after.load(), 5);
  }
}

TEST(ThreadPool, AFailingWorkerSetupIsRethrown) {
  ThreadPool pool(3);
  std::atomic<int> made{0};
  EXPECT_THROW(pool.parallel_for(100,
                                 [&](int t) {
                                   ++made;
                                   if (t == 2) throw std::runtime_error("no environment");
                                   return [](std::size_t) {};
                                 }),
               std::runtime_error);
  EXPECT_GE(made.load(), 1);
}

TEST(ThreadPool, RunWaitsForTheOthersWhenTheCallersTaskThrows) {
  // Task 0 throws at once; task 1 still uses the caller's state for a while. run() must not
  // return (and unwind that state) before task 1 is done, and rethrows task 0's error.
  ThreadPool pool(2);
  std::atomic<bool> task1_done{false};
  try {
    pool.run(2, [&](int t) {
      if (t == 0) throw std::runtime_error("task 0");
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      task1_done = true;
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 0");
    EXPECT_TRUE(task1_done.load());
  }
  // Only the helper's task throws: rethrown too.
  EXPECT_THROW(pool.run(2,
                        [&](int t) {
                          if (t == 1) throw std::out_of_range("task 1");
                        }),
               std::out_of_range);
}

}  // namespace
}  // namespace tpgx
