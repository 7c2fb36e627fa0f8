#pragma once
// The dense linear algebra of the PPO networks (matrix products, bias and activation, their
// gradients), written so that every output is one sequential sum in a fixed order. Vector units
// only ever compute independent outputs side by side (lanes), never split a sum, and the kernels
// are built without floating-point contraction (no FMA), so the result of every call is the same
// bit for bit whatever the instruction set: SSE2, AVX2, AVX-512 or NEON. Instruction sets only
// change the speed, and the fastest one the CPU has is chosen at run time (docs/ppo.md).
//
// Matrices are column-major with an explicit leading dimension, as BLAS.
#include <cstddef>

#include "core/ppo/config.hpp"

namespace tpgx::ppo {

// The instruction sets kernels are built for. Generic is the compiler's baseline for the target
// (x86-64: SSE2), always present; Avx2 exists on x86-64 builds and runs where the CPU has AVX2.
enum class KernelIsa { Generic, Avx2 };

// One Adam step's scalars, as torch computes them (bias corrections in double, rounded to T).
template <class T>
struct AdamConstants {
  T step_size, bias_correction2_sqrt, eps, beta1, beta2, one_minus_beta1, one_minus_beta2;
};

template <class T>
struct DenseKernels {
  // C[r + c*ldc] = sum over k = 0..depth-1, in that order, of A[r + k*lda] * B[k*b_depth + c*b_col]
  // for r < rows, c < cols (C is overwritten). b_depth and b_col let B be read transposed.
  void (*gemm)(int rows, int cols, int depth, const T* a, std::ptrdiff_t lda, const T* b,
               std::ptrdiff_t b_depth, std::ptrdiff_t b_col, T* c, std::ptrdiff_t ldc);
  // z[r + c*rows] = act(z[r + c*rows] + bias[r]); `hidden` false leaves the output linear.
  void (*bias_activation)(int rows, int cols, const T* bias, bool hidden, Activation act, T* z);
  // sums[r] = sum over c, in order, of d[r + c*rows].
  void (*row_sums)(int rows, int cols, const T* d, T* sums);
  // d *= act'(pre-activation), given the activation's output h (relu: h > 0; tanh: 1 - h^2).
  void (*activation_backward)(int rows, int cols, const T* h, Activation act, T* d);
  // torch's Adam: m = b1 m + (1-b1) g; v = b2 v + (1-b2) g^2; p -= step m / (sqrt(v)/bc2 + eps).
  void (*adam_update)(std::size_t n, const AdamConstants<T>& k, const T* g, T* m, T* v, T* p);
  // Sum of squares in double, in a fixed association (dense_kernels_impl.hpp).
  double (*squared_norm)(const T* x, std::size_t n);
};

// The kernels of the best instruction set this CPU runs, or the one named by the environment
// variable TPGX_PPO_KERNELS ("generic" or "avx2"; an unavailable one falls back to generic).
template <class T>
const DenseKernels<T>& dense_kernels();
KernelIsa active_kernel_isa();
// Makes every later call use `isa` (tests and benchmarks compare them; results never change).
// Throws std::runtime_error when this build or CPU does not have it.
void select_kernel_isa(KernelIsa isa);

// The kernels of one instruction set (for tests: they must agree bit for bit). Throws
// std::runtime_error when this build or CPU does not have it.
template <class T>
const DenseKernels<T>& dense_kernels_for(KernelIsa isa);
bool kernel_isa_available(KernelIsa isa);
const char* kernel_isa_name(KernelIsa isa);

}  // namespace tpgx::ppo
