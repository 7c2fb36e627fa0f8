#include "core/ppo/mlp.hpp"

#include <Eigen/Dense>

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

template <class T>
struct Mlp<T>::Workspace {
  std::vector<Mat<T>> act;    // act[l]: output of layer l after its activation
  std::vector<Mat<T>> delta;  // delta[l]: dL/d(pre-activation of layer l), hidden layers only
  const T* input = nullptr;
  int n = 0;

  void reserve(const std::vector<int>& sizes, int cols) {
    const std::size_t layers = sizes.size() - 1;
    act.resize(layers);
    delta.resize(layers);
    if (act[0].cols() >= cols) return;
    for (std::size_t l = 0; l < layers; ++l) {
      act[l].resize(sizes[l + 1], cols);
      delta[l].resize(sizes[l + 1], cols);
    }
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
  const int last = layers() - 1;
  for (int l = 0; l <= last; ++l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    const Eigen::Map<const Mat<T>> W(params_.data() + weight_offset(l), out, in);
    const Eigen::Map<const Vec<T>> b(params_.data() + bias_offset(l), out);
    auto z = w.act[l].leftCols(n);
    if (l == 0)
      z.noalias() = W * Eigen::Map<const Mat<T>>(input, in, n);
    else
      z.noalias() = W * w.act[l - 1].leftCols(n);
    z.colwise() += b;
    if (l == last) break;
    if (activation_ == Activation::Relu)
      z = z.cwiseMax(T(0));
    else
      z = z.array().tanh().matrix();
  }
  return w.act[last].data();
}

template <class T>
void Mlp<T>::backward(const T* grad_output, T* grad) {
  Workspace& w = *work_;
  const int n = w.n;
  for (int l = layers() - 1; l >= 0; --l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    const Eigen::Map<const Mat<T>> d_out(l == layers() - 1 ? grad_output : w.delta[l].data(), out,
                                         n);
    Eigen::Map<Mat<T>> dW(grad + weight_offset(l), out, in);
    if (l == 0)
      dW.noalias() = d_out * Eigen::Map<const Mat<T>>(w.input, in, n).transpose();
    else
      dW.noalias() = d_out * w.act[l - 1].leftCols(n).transpose();
    Eigen::Map<Vec<T>>(grad + bias_offset(l), out) = d_out.rowwise().sum();
    if (l == 0) break;
    const Eigen::Map<const Mat<T>> W(params_.data() + weight_offset(l), out, in);
    auto d_in = w.delta[l - 1].leftCols(n);
    const auto h = w.act[l - 1].leftCols(n);
    d_in.noalias() = W.transpose() * d_out;
    if (activation_ == Activation::Relu)
      d_in = (h.array() > T(0)).select(d_in, T(0));
    else
      d_in.array() *= T(1) - h.array().square();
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
