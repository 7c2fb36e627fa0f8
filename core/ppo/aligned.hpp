#pragma once
// Storage for the network buffers: 64-byte aligned (a cache line, an AVX-512 vector), so vector
// loads never straddle cache lines. Results do not depend on it: the kernels' sums have a fixed
// order whatever the addresses (dense_kernels.hpp).
#include <cstddef>
#include <new>
#include <vector>

namespace tpgx::ppo {

template <class T>
struct AlignedAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlignment{64};
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, kAlignment); }
  template <class U>
  bool operator==(const AlignedAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

}  // namespace tpgx::ppo
