// The kernels built for AVX2 (x86-64 builds only, -mavx2 and no FMA: see dense_kernels.hpp);
// dense_kernels.cpp calls them only on a CPU that has AVX2.
#define TPGX_PPO_ROW_VECTORS 2  // lane groups of rows per block (dense_kernels_impl.hpp)
#include "core/ppo/dense_kernels_impl.hpp"

namespace tpgx::ppo::detail {

const DenseKernels<float>& avx2_kernels_f32() { return kKernels<float>; }
const DenseKernels<double>& avx2_kernels_f64() { return kKernels<double>; }

}  // namespace tpgx::ppo::detail
