// The kernels for the compiler's baseline instruction set (x86-64: SSE2): always available.
#define TPGX_PPO_ROW_VECTORS 1  // lane groups of rows per block (dense_kernels_impl.hpp)
#include "core/ppo/dense_kernels_impl.hpp"

namespace tpgx::ppo::detail {

const DenseKernels<float>& generic_kernels_f32() { return kKernels<float>; }
const DenseKernels<double>& generic_kernels_f64() { return kKernels<double>; }

}  // namespace tpgx::ppo::detail
