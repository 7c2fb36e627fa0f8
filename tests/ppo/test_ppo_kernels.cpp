// The dense kernels: a long-double reference for every operation, and the same bits from every
// instruction set (dense_kernels.hpp), down to a whole training run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "core/ppo/dense_kernels.hpp"
#include "core/ppo/model.hpp"
#include "core/ppo/trainer.hpp"
#include "core/util/rng.hpp"
#include "tests/ppo/ppo_testing.hpp"

namespace tpgx::ppo {
namespace {

std::vector<KernelIsa> available_isas() {
  std::vector<KernelIsa> isas;
  for (KernelIsa isa : {KernelIsa::Generic, KernelIsa::Avx2})
    if (kernel_isa_available(isa)) isas.push_back(isa);
  return isas;
}

template <class T>
std::vector<T> random_values(std::size_t n, Rng& rng) {
  std::vector<T> v(n);
  for (T& x : v) x = static_cast<T>(rng.uniform(-2, 2));
  return v;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Shapes with every remainder: rows not a multiple of the lanes or of the row block, columns not a
// multiple of the column block, B read plainly and transposed.
struct Shape {
  int rows, cols, depth;
  bool transposed;
};
const Shape kShapes[] = {{64, 64, 72, false}, {40, 9, 64, false}, {1, 7, 64, false},
                         {64, 72, 64, true},  {23, 5, 3, true},   {72, 64, 40, false}};

template <class T>
void check_gemm(KernelIsa isa, const Shape& s, std::vector<T>* out) {
  Rng rng(static_cast<std::uint64_t>(s.rows * 1000 + s.cols * 10 + s.depth));
  const std::vector<T> a = random_values<T>(static_cast<std::size_t>(s.rows) * s.depth, rng);
  const std::vector<T> b = random_values<T>(static_cast<std::size_t>(s.depth) * s.cols, rng);
  const std::ptrdiff_t b_depth = s.transposed ? s.cols : 1, b_col = s.transposed ? 1 : s.depth;
  out->assign(static_cast<std::size_t>(s.rows) * s.cols, T(-7));
  dense_kernels_for<T>(isa).gemm(s.rows, s.cols, s.depth, a.data(), s.rows, b.data(), b_depth,
                                 b_col, out->data(), s.rows);
  for (int r = 0; r < s.rows; ++r)
    for (int c = 0; c < s.cols; ++c) {
      long double exact = 0, sequential_bound = 0;
      for (int k = 0; k < s.depth; ++k) {
        const long double p =
            static_cast<long double>(a[r + k * s.rows]) * b[k * b_depth + c * b_col];
        exact += p;
        sequential_bound += std::abs(p);
      }
      // A sequential sum of depth terms errs by at most about depth ulps of the absolute sum.
      const long double tol = sequential_bound * s.depth * std::numeric_limits<T>::epsilon();
      EXPECT_NEAR(static_cast<double>((*out)[r + c * s.rows]), static_cast<double>(exact),
                  static_cast<double>(tol))
          << kernel_isa_name(isa) << " " << r << "," << c;
    }
}

TEST(PpoKernels, GemmMatchesLongDoubleOnEveryShape) {
  for (KernelIsa isa : available_isas())
    for (const Shape& s : kShapes) {
      std::vector<float> f;
      std::vector<double> d;
      check_gemm<float>(isa, s, &f);
      check_gemm<double>(isa, s, &d);
    }
}

TEST(PpoKernels, EveryInstructionSetGivesTheSameBits) {
  const std::vector<KernelIsa> isas = available_isas();
  if (isas.size() < 2) GTEST_SKIP() << "this CPU runs only the generic kernels";
  for (const Shape& s : kShapes) {
    std::vector<float> generic, fast;
    check_gemm<float>(KernelIsa::Generic, s, &generic);
    check_gemm<float>(KernelIsa::Avx2, s, &fast);
    EXPECT_TRUE(same_bits(generic, fast)) << s.rows << "x" << s.cols << "x" << s.depth;
  }
  Rng rng(5);
  const std::size_t n = 1003;  // not a multiple of any vector width
  const std::vector<float> g = random_values<float>(n, rng), h = random_values<float>(n, rng);
  const std::vector<float> bias = random_values<float>(17, rng);
  const AdamConstants<float> k{3e-4f, 0.3f, 1e-5f, 0.9f, 0.999f, 0.1f, 0.001f};
  std::vector<std::vector<float>> results;
  std::vector<double> norms;
  for (KernelIsa isa : isas) {
    const DenseKernels<float>& kernels = dense_kernels_for<float>(isa);
    std::vector<float> m(n, 0.25f), v(n, 0.5f), p = h, z = g, d = g, sums(17);
    kernels.adam_update(n, k, g.data(), m.data(), v.data(), p.data());
    kernels.bias_activation(17, 59, bias.data(), true, Activation::Tanh, z.data());
    kernels.activation_backward(17, 59, h.data(), Activation::Relu, d.data());
    kernels.row_sums(17, 59, g.data(), sums.data());
    norms.push_back(kernels.squared_norm(g.data(), n));
    std::vector<float> all;
    for (const auto* part : {&m, &v, &p, &z, &d, &sums})
      all.insert(all.end(), part->begin(), part->end());
    results.push_back(all);
  }
  EXPECT_TRUE(same_bits(results[0], results[1]));
  EXPECT_EQ(norms[0], norms[1]);
}

TEST(PpoKernels, SquaredNormHasItsFixedAssociation) {
  const std::vector<float> x{1, 2, 3, 4, 5, 6, 7};
  // Elements go to sum i mod 4: s0 = 1 + 25, s1 = 4 + 36, s2 = 9 + 49, s3 = 16.
  EXPECT_EQ(dense_kernels<float>().squared_norm(x.data(), x.size()), (26.0 + 40.0) + (58.0 + 16.0));
}

TEST(PpoKernels, TrainingRunIsTheSameOnEveryInstructionSet) {
  const std::vector<KernelIsa> isas = available_isas();
  if (isas.size() < 2) GTEST_SKIP() << "this CPU runs only the generic kernels";
  const KernelIsa before = active_kernel_isa();
  std::vector<std::string> models;
  for (KernelIsa isa : isas) {
    select_kernel_isa(isa);
    PpoTrainer t({testing::tiny_config(), testing::static50(), 3, 2});
    t.run_update();
    t.run_update();
    models.push_back(model_to_json(t.model()).dump());
  }
  select_kernel_isa(before);
  EXPECT_EQ(models[0], models[1]);
}

}  // namespace
}  // namespace tpgx::ppo
