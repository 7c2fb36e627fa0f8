#pragma once
// A multi-layer perceptron over a flat parameter array, with a batched forward pass and a
// hand-written backward pass. Hidden layers use the activation, the output layer is linear.
// Samples are columns: an input batch is sizes[0] x n, column-major (one observation after
// another). Instantiated for float (training, inference) and double (gradient checks); Eigen
// stays inside mlp.cpp, so this header can be included from code built without core/ppo's flags.
#include <cstddef>
#include <memory>
#include <vector>

#include "core/ppo/aligned.hpp"
#include "core/ppo/config.hpp"
#include "core/util/rng.hpp"

namespace tpgx::ppo {

template <class T>
class Mlp {
 public:
  // sizes = {inputs, hidden..., outputs}; at least 2 entries.
  Mlp(std::vector<int> sizes, Activation activation);
  ~Mlp();
  Mlp(const Mlp& other);
  Mlp& operator=(const Mlp& other);
  Mlp(Mlp&&) noexcept;
  Mlp& operator=(Mlp&&) noexcept;

  const std::vector<int>& sizes() const { return sizes_; }
  Activation activation() const { return activation_; }
  int layers() const { return static_cast<int>(sizes_.size()) - 1; }
  int inputs() const { return sizes_.front(); }
  int outputs() const { return sizes_.back(); }
  // Layer l (0-based) holds W (sizes[l+1] x sizes[l], column-major) at weight_offset(l), then
  // its bias (sizes[l+1]) at bias_offset(l).
  std::size_t weight_offset(int layer) const { return offsets_[static_cast<std::size_t>(layer)]; }
  std::size_t bias_offset(int layer) const;
  std::size_t parameter_count() const { return params_.size(); }
  T* parameters() { return params_.data(); }
  const T* parameters() const { return params_.data(); }
  // Multiply-adds of one sample's forward pass.
  std::size_t multiply_adds() const;

  // Forward pass of n samples; returns the outputs (outputs() x n, column-major), valid until the
  // next forward. `input` must stay valid until backward(). Allocates only when n grows.
  const T* forward(const T* input, int n);
  // Gradient of a loss with dL/doutput = grad_output (outputs() x n of the last forward) with
  // respect to every parameter, written (not added) to grad[0, parameter_count()).
  void backward(const T* grad_output, T* grad);
  // Gradient of the same loss with respect to the input of the last forward (inputs() x n,
  // written), for attribution; the parameters' gradients are not computed. Uses the kernels of
  // backward, so it changes nothing of training.
  void input_gradient(const T* grad_output, T* grad_input);

 private:
  struct Workspace;
  // Layer l's weights transposed into the workspace (lanes contiguous for d_in = W^T d_out).
  const T* transposed_weights(int l);
  std::vector<int> sizes_;
  Activation activation_;
  std::vector<std::size_t> offsets_;
  AlignedVector<T> params_;
  std::unique_ptr<Workspace> work_;
};

// PyTorch's nn.init.orthogonal_ on every weight matrix (layer l with gains[l]), biases 0: W has
// orthonormal rows (out <= in) or columns (out > in), times the gain.
template <class T>
void orthogonal_init(Mlp<T>& net, const std::vector<double>& gains, Rng& rng);

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace tpgx::ppo
