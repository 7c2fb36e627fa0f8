#pragma once
// Adam as torch.optim.Adam (no weight decay, no amsgrad) and the global-norm gradient clipping
// of torch.nn.utils.clip_grad_norm_, over flat parameter arrays. Adam is elementwise, so one
// instance per network with the same step count equals one over all parameters.
#include <cstddef>
#include <vector>

namespace tpgx::ppo {

struct AdamSettings {
  double learning_rate = 3e-4, beta1 = 0.9, beta2 = 0.999, eps = 1e-5;
};

template <class T>
class Adam {
 public:
  Adam(std::size_t size, AdamSettings settings);
  // m = b1 m + (1 - b1) g; v = b2 v + (1 - b2) g^2;
  // p -= lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
  void step(T* params, const T* grad);

  long steps = 0;
  std::vector<T> m, v;  // first and second moments

 private:
  AdamSettings settings_;
};

// Sum of squares, accumulated in double.
template <class T>
double squared_norm(const T* x, std::size_t n);
// torch's factor: min(1, max_norm / (sqrt(total_squared_norm) + 1e-6)).
double clip_coefficient(double total_squared_norm, double max_norm);
template <class T>
void scale(T* x, std::size_t n, double factor);

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace tpgx::ppo
