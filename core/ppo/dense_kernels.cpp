#include "core/ppo/dense_kernels.hpp"

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace tpgx::ppo {
namespace detail {
const DenseKernels<float>& generic_kernels_f32();
const DenseKernels<double>& generic_kernels_f64();
#if TPGX_PPO_HAVE_AVX2_KERNELS
const DenseKernels<float>& avx2_kernels_f32();
const DenseKernels<double>& avx2_kernels_f64();
#endif
}  // namespace detail

namespace {

KernelIsa choose_isa() {
  const char* forced = std::getenv("TPGX_PPO_KERNELS");
  if (forced && std::string(forced) == "generic") return KernelIsa::Generic;
  return kernel_isa_available(KernelIsa::Avx2) ? KernelIsa::Avx2 : KernelIsa::Generic;
}

template <class T>
const DenseKernels<T>& table(KernelIsa isa) {
#if TPGX_PPO_HAVE_AVX2_KERNELS
  if (isa == KernelIsa::Avx2) {
    if constexpr (std::is_same_v<T, float>)
      return detail::avx2_kernels_f32();
    else
      return detail::avx2_kernels_f64();
  }
#endif
  (void)isa;
  if constexpr (std::is_same_v<T, float>)
    return detail::generic_kernels_f32();
  else
    return detail::generic_kernels_f64();
}

}  // namespace

bool kernel_isa_available(KernelIsa isa) {
  if (isa == KernelIsa::Generic) return true;
#if TPGX_PPO_HAVE_AVX2_KERNELS
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

const char* kernel_isa_name(KernelIsa isa) { return isa == KernelIsa::Avx2 ? "avx2" : "generic"; }

namespace {
std::atomic<KernelIsa>& chosen_isa() {
  static std::atomic<KernelIsa> isa{choose_isa()};
  return isa;
}
}  // namespace

KernelIsa active_kernel_isa() { return chosen_isa().load(std::memory_order_relaxed); }

void select_kernel_isa(KernelIsa isa) {
  if (!kernel_isa_available(isa))
    throw std::runtime_error(std::string("PPO kernels for ") + kernel_isa_name(isa) +
                             " are not available in this build or on this CPU");
  chosen_isa().store(isa, std::memory_order_relaxed);
}

template <class T>
const DenseKernels<T>& dense_kernels() {
  return table<T>(active_kernel_isa());
}

template <class T>
const DenseKernels<T>& dense_kernels_for(KernelIsa isa) {
  if (!kernel_isa_available(isa))
    throw std::runtime_error(std::string("PPO kernels for ") + kernel_isa_name(isa) +
                             " are not available in this build or on this CPU");
  return table<T>(isa);
}

template const DenseKernels<float>& dense_kernels<float>();
template const DenseKernels<double>& dense_kernels<double>();
template const DenseKernels<float>& dense_kernels_for<float>(KernelIsa);
template const DenseKernels<double>& dense_kernels_for<double>(KernelIsa);

}  // namespace tpgx::ppo
