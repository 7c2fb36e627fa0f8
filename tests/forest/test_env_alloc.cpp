// No allocation per step (fix 6), nor per reset once constructed: counted by replacing the global
// operator new of this test program.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "core/forest/env.hpp"
#include "core/forest/random_rollout.hpp"
#include "tests/forest/forest_testing.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace tpgx::forest {
namespace {

TEST(ForestEnvAllocation, TheCounterCounts) {
  const long before = allocations.load();
  auto probe = std::make_unique<int>(1);
  EXPECT_EQ(allocations.load() - before, 1);
}

TEST(ForestEnvAllocation, StepAndResetAllocateNothing) {
  for (const ForestConfig& c :
       {forest_test::static50(), forest_test::static100(), forest_test::dynamic()}) {
    RandomRollout rollout(c, 1);  // constructs and resets: allocates
    const long before = allocations.load();
    rollout.run(300000);
    EXPECT_EQ(allocations.load() - before, 0);
    EXPECT_GT(rollout.episodes(), 100u);
  }
}

}  // namespace
}  // namespace tpgx::forest
