#include "core/ppo/mlp.hpp"

#include <Eigen/Dense>

#include "core/ppo/dense_kernels.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tpgx::ppo {
namespace {

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// A standard normal draw (Box-Muller; 1 - u keeps the log finite).
double normal(Rng& rng) {
  const double u1 = 1.0 - rng.uniform01(), u2 = rng.uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace

// Per-layer buffers of the last forward pass and of backward, 64-byte aligned, grown only when a
// batch is larger than any before.
template <class T>
struct Mlp<T>::Workspace {
  std::vector<AlignedVector<T>> act;    // act[l]: output of layer l after its activation
  std::vector<AlignedVector<T>> delta;  // delta[l]: dL/d(pre-activation of layer l), hidden only
  std::vector<AlignedVector<T>> transposed;  // W^T of layer l (in x out), for dL/dinput
  const T* input = nullptr;
  int n = 0, capacity = 0;

  void reserve(const std::vector<int>& sizes, int cols) {
    const std::size_t layers = sizes.size() - 1;
    if (act.size() != layers) {
      act.resize(layers);
      delta.resize(layers);
      transposed.resize(layers);
      capacity = 0;
    }
    if (capacity >= cols) return;
    for (std::size_t l = 0; l < layers; ++l) {
      act[l].resize(static_cast<std::size_t>(sizes[l + 1]) * cols);
      delta[l].resize(static_cast<std::size_t>(sizes[l + 1]) * cols);
      transposed[l].resize(static_cast<std::size_t>(sizes[l + 1]) * sizes[l]);
    }
    capacity = cols;
  }
};

template <class T>
Mlp<T>::Mlp(std::vector<int> sizes, Activation activation)
    : sizes_(std::move(sizes)), activation_(activation), work_(std::make_unique<Workspace>()) {
  if (sizes_.size() < 2)
    throw std::invalid_argument("an MLP needs at least an input and an output size");
  std::size_t at = 0;
  for (std::size_t l = 0; l + 1 < sizes_.size(); ++l) {
    if (sizes_[l] < 1 || sizes_[l + 1] < 1)
      throw std::invalid_argument("MLP layer sizes must be positive");
    offsets_.push_back(at);
    at += static_cast<std::size_t>(sizes_[l]) * sizes_[l + 1] + sizes_[l + 1];
  }
  params_.assign(at, T(0));
}

template <class T>
Mlp<T>::~Mlp() = default;
template <class T>
Mlp<T>::Mlp(const Mlp& o)
    : sizes_(o.sizes_),
      activation_(o.activation_),
      offsets_(o.offsets_),
      params_(o.params_),
      work_(std::make_unique<Workspace>()) {}
template <class T>
Mlp<T>& Mlp<T>::operator=(const Mlp& o) {
  if (this != &o) {
    sizes_ = o.sizes_;
    activation_ = o.activation_;
    offsets_ = o.offsets_;
    params_ = o.params_;
    work_ = std::make_unique<Workspace>();
  }
  return *this;
}
template <class T>
Mlp<T>::Mlp(Mlp&&) noexcept = default;
template <class T>
Mlp<T>& Mlp<T>::operator=(Mlp&&) noexcept = default;

template <class T>
std::size_t Mlp<T>::bias_offset(int layer) const {
  const auto l = static_cast<std::size_t>(layer);
  return offsets_[l] + static_cast<std::size_t>(sizes_[l]) * sizes_[l + 1];
}

template <class T>
std::size_t Mlp<T>::multiply_adds() const {
  std::size_t m = 0;
  for (std::size_t l = 0; l + 1 < sizes_.size(); ++l)
    m += static_cast<std::size_t>(sizes_[l]) * sizes_[l + 1];
  return m;
}

template <class T>
const T* Mlp<T>::forward(const T* input, int n) {
  Workspace& w = *work_;
  w.reserve(sizes_, n);
  w.input = input;
  w.n = n;
  const DenseKernels<T>& k = dense_kernels<T>();
  const int last = layers() - 1;
  for (int l = 0; l <= last; ++l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    const T* x = l == 0 ? input : w.act[l - 1].data();
    T* z = w.act[l].data();
    k.gemm(out, n, in, params_.data() + weight_offset(l), out, x, 1, in, z, out);
    k.bias_activation(out, n, params_.data() + bias_offset(l), l != last, activation_, z);
  }
  return w.act[last].data();
}

template <class T>
const T* Mlp<T>::transposed_weights(int l) {
  const int in = sizes_[l], out = sizes_[l + 1];
  const T* weights = params_.data() + weight_offset(l);
  T* wt = work_->transposed[l].data();
  for (int o = 0; o < out; ++o)
    for (int i = 0; i < in; ++i)
      wt[i + static_cast<std::size_t>(o) * in] = weights[o + static_cast<std::size_t>(i) * out];
  return wt;
}

template <class T>
void Mlp<T>::backward(const T* grad_output, T* grad) {
  Workspace& w = *work_;
  const int n = w.n;
  const DenseKernels<T>& k = dense_kernels<T>();
  for (int l = layers() - 1; l >= 0; --l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    const T* d_out = l == layers() - 1 ? grad_output : w.delta[l].data();
    const T* x = l == 0 ? w.input : w.act[l - 1].data();
    // dW = d_out x^T: depth runs over the samples, x read transposed.
    k.gemm(out, in, n, d_out, out, x, in, 1, grad + weight_offset(l), out);
    k.row_sums(out, n, d_out, grad + bias_offset(l));
    if (l == 0) break;
    // d_in = W^T d_out, with W^T laid out so its lanes are contiguous.
    const T* wt = transposed_weights(l);
    T* d_in = w.delta[l - 1].data();
    k.gemm(in, n, out, wt, in, d_out, 1, out, d_in, in);
    k.activation_backward(in, n, w.act[l - 1].data(), activation_, d_in);
  }
}

template <class T>
void Mlp<T>::input_gradient(const T* grad_output, T* grad_input) {
  Workspace& w = *work_;
  const int n = w.n;
  const DenseKernels<T>& k = dense_kernels<T>();
  for (int l = layers() - 1; l >= 0; --l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    const T* d_out = l == layers() - 1 ? grad_output : w.delta[l].data();
    const T* wt = transposed_weights(l);
    T* d_in = l == 0 ? grad_input : w.delta[l - 1].data();
    k.gemm(in, n, out, wt, in, d_out, 1, out, d_in, in);
    if (l > 0) k.activation_backward(in, n, w.act[l - 1].data(), activation_, d_in);
  }
}

template <class T>
void orthogonal_init(Mlp<T>& net, const std::vector<double>& gains, Rng& rng) {
  if (gains.size() != static_cast<std::size_t>(net.layers()))
    throw std::invalid_argument("orthogonal_init: " + std::to_string(gains.size()) + " gains for " +
                                std::to_string(net.layers()) + " layers");
  T* p = net.parameters();
  for (int l = 0; l < net.layers(); ++l) {
    const int in = net.sizes()[l], out = net.sizes()[l + 1];
    // Orthonormalise the columns of a tall Gaussian matrix (transposed when out < in).
    const int tall = std::max(in, out), wide = std::min(in, out);
    Mat<double> g(tall, wide);
    for (int j = 0; j < wide; ++j)
      for (int i = 0; i < tall; ++i) g(i, j) = normal(rng);
    const Eigen::HouseholderQR<Mat<double>> qr(g);
    Mat<double> q = qr.householderQ() * Mat<double>::Identity(tall, wide);
    // Signs of R's diagonal make the distribution uniform (Haar), as torch does.
    for (int j = 0; j < wide; ++j)
      if (qr.matrixQR()(j, j) < 0) q.col(j) = -q.col(j);
    const Mat<double> weights =
        (out >= in ? q : Mat<double>(q.transpose())) * gains[static_cast<std::size_t>(l)];
    Eigen::Map<Mat<T>>(p + net.weight_offset(l), out, in) = weights.template cast<T>();
    Eigen::Map<Vec<T>>(p + net.bias_offset(l), out).setZero();
  }
}

template class Mlp<float>;
template class Mlp<double>;
template void orthogonal_init<float>(Mlp<float>&, const std::vector<double>&, Rng&);
template void orthogonal_init<double>(Mlp<double>&, const std::vector<double>&, Rng&);

}  // namespace tpgx::ppo
