#pragma once
// Storage for everything the Eigen kernels read or write: 64-byte aligned (an AVX-512 vector), so
// their vector loops split arrays the same way whatever address malloc returned. With plain
// std::vector (16-byte aligned), a sum's association, and so its rounding, would change from run
// to run and from thread to thread.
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
