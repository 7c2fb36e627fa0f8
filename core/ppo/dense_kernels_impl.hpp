// The kernels' code, included once per instruction set by dense_kernels_<isa>.cpp, each built
// with its own -m flags and -ffp-contract=off. Everything here has internal linkage, so the copies
// never meet at link time (one copy's AVX2 code can never stand in for another's). Not a header
// to include anywhere else.
#include <cmath>
#include <cstring>

#include "core/ppo/dense_kernels.hpp"

// Without AVX, GCC notes that a 32-byte vector passed by value has another ABI. Every function
// here has internal linkage and is inlined, so no ABI is crossed.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace tpgx::ppo {
namespace {

// GCC/Clang vector extensions: 32 bytes of lanes. On SSE2 the compiler splits each operation
// into two 16-byte ones; every lane is still computed on its own, in IEEE arithmetic.
template <class T>
struct Lanes;
template <>
struct Lanes<float> {
  typedef float type __attribute__((vector_size(32)));
  static constexpr int width = 8;
};
template <>
struct Lanes<double> {
  typedef double type __attribute__((vector_size(32)));
  static constexpr int width = 4;
};

template <class T>
inline typename Lanes<T>::type load(const T* p) {
  typename Lanes<T>::type v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
inline void store(T* p, typename Lanes<T>::type v) {
  std::memcpy(p, &v, sizeof v);
}

// A block of the output: kRowVectors lane groups of rows x kColumnBlock columns, each with its own
// accumulator, so that the additions of one step over k are independent (the adder's latency is
// hidden) while each A lane group is loaded once per k. The block shape changes speed only: every
// output is still the same sequential sum. TPGX_PPO_ROW_VECTORS comes from the including file.
constexpr int kRowVectors = TPGX_PPO_ROW_VECTORS;
constexpr int kColumnBlock = 4;

// Rows [r, r + rv * width) x columns [c, c + cols).
template <class T, int rv, int cols>
inline void gemm_block(int r, int c, int depth, const T* a, std::ptrdiff_t lda, const T* b,
                       std::ptrdiff_t b_depth, std::ptrdiff_t b_col, T* out, std::ptrdiff_t ldc) {
  using V = typename Lanes<T>::type;
  constexpr int w = Lanes<T>::width;
  V acc[rv][cols] = {};
  const T* ak = a + r;
  const T* bk = b + c * b_col;
  for (int k = 0; k < depth; ++k, ak += lda, bk += b_depth) {
    V lanes[rv];
    for (int i = 0; i < rv; ++i) lanes[i] = load(ak + i * w);
    for (int j = 0; j < cols; ++j) {
      const T x = bk[j * b_col];
      for (int i = 0; i < rv; ++i) acc[i][j] += lanes[i] * x;
    }
  }
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rv; ++i) store(out + r + i * w + (c + j) * ldc, acc[i][j]);
}

// Every column of a band of rv lane groups of rows.
template <class T, int rv>
inline void gemm_band(int r, int cols, int depth, const T* a, std::ptrdiff_t lda, const T* b,
                      std::ptrdiff_t b_depth, std::ptrdiff_t b_col, T* out, std::ptrdiff_t ldc) {
  int c = 0;
  for (; c + kColumnBlock <= cols; c += kColumnBlock)
    gemm_block<T, rv, kColumnBlock>(r, c, depth, a, lda, b, b_depth, b_col, out, ldc);
  for (; c < cols; ++c) gemm_block<T, rv, 1>(r, c, depth, a, lda, b, b_depth, b_col, out, ldc);
}

// One row, one column: the same order of operations as a lane, for the rows left over.
template <class T>
inline T gemm_scalar(int r, int c, int depth, const T* a, std::ptrdiff_t lda, const T* b,
                     std::ptrdiff_t b_depth, std::ptrdiff_t b_col) {
  T acc = 0;
  for (int k = 0; k < depth; ++k) acc += a[r + k * lda] * b[k * b_depth + c * b_col];
  return acc;
}

template <class T>
void gemm(int rows, int cols, int depth, const T* a, std::ptrdiff_t lda, const T* b,
          std::ptrdiff_t b_depth, std::ptrdiff_t b_col, T* out, std::ptrdiff_t ldc) {
  constexpr int w = Lanes<T>::width;
  int r = 0;
  for (; r + kRowVectors * w <= rows; r += kRowVectors * w)
    gemm_band<T, kRowVectors>(r, cols, depth, a, lda, b, b_depth, b_col, out, ldc);
  for (; r + w <= rows; r += w)
    gemm_band<T, 1>(r, cols, depth, a, lda, b, b_depth, b_col, out, ldc);
  for (; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      out[r + c * ldc] = gemm_scalar(r, c, depth, a, lda, b, b_depth, b_col);
}

template <class T>
void bias_activation(int rows, int cols, const T* bias, bool hidden, Activation act, T* z) {
  for (int c = 0; c < cols; ++c) {
    T* col = z + static_cast<std::ptrdiff_t>(c) * rows;
    for (int r = 0; r < rows; ++r) {
      const T x = col[r] + bias[r];
      col[r] = !hidden ? x : act == Activation::Relu ? (x > T(0) ? x : T(0)) : std::tanh(x);
    }
  }
}

template <class T>
void row_sums(int rows, int cols, const T* d, T* sums) {
  for (int r = 0; r < rows; ++r) sums[r] = 0;
  for (int c = 0; c < cols; ++c) {
    const T* col = d + static_cast<std::ptrdiff_t>(c) * rows;
    for (int r = 0; r < rows; ++r) sums[r] += col[r];
  }
}

template <class T>
void activation_backward(int rows, int cols, const T* h, Activation act, T* d) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(rows) * cols;
  if (act == Activation::Relu) {
    for (std::ptrdiff_t i = 0; i < n; ++i) d[i] = h[i] > T(0) ? d[i] : T(0);
  } else {
    for (std::ptrdiff_t i = 0; i < n; ++i) d[i] *= T(1) - h[i] * h[i];
  }
}

template <class T>
void adam_update(std::size_t n, const AdamConstants<T>& k, const T* g, T* m, T* v, T* p) {
  for (std::size_t i = 0; i < n; ++i) {
    m[i] = k.beta1 * m[i] + k.one_minus_beta1 * g[i];
    v[i] = k.beta2 * v[i] + k.one_minus_beta2 * g[i] * g[i];
    p[i] -= k.step_size * m[i] / (std::sqrt(v[i]) / k.bias_correction2_sqrt + k.eps);
  }
}

// Four partial sums in double (element i goes to sum i mod 4), added as (s0 + s1) + (s2 + s3):
// a fixed association, so the same bits on every instruction set.
template <class T>
double squared_norm(const T* x, std::size_t n) {
  double s[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (int j = 0; j < 4; ++j) s[j] += static_cast<double>(x[i + j]) * x[i + j];
  for (int j = 0; i < n; ++i, ++j) s[j] += static_cast<double>(x[i]) * x[i];
  return (s[0] + s[1]) + (s[2] + s[3]);
}

template <class T>
constexpr DenseKernels<T> kKernels{gemm<T>,        bias_activation<T>,
                                   row_sums<T>,    activation_backward<T>,
                                   adam_update<T>, squared_norm<T>};

}  // namespace
}  // namespace tpgx::ppo
