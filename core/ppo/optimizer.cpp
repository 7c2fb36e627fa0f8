#include "core/ppo/optimizer.hpp"

#include "core/ppo/dense_kernels.hpp"

#include <algorithm>
#include <cmath>

namespace tpgx::ppo {

template <class T>
Adam<T>::Adam(std::size_t size, AdamSettings settings)
    : m(size, T(0)), v(size, T(0)), settings_(settings) {}

template <class T>
void Adam<T>::step(T* p, const T* g) {
  ++steps;
  const double t = static_cast<double>(steps);
  const double b1 = settings_.beta1, b2 = settings_.beta2;
  // As torch: the bias corrections are scalars in double, the tensor arithmetic in T.
  const AdamConstants<T> k{static_cast<T>(settings_.learning_rate / (1 - std::pow(b1, t))),
                           static_cast<T>(std::sqrt(1 - std::pow(b2, t))),
                           static_cast<T>(settings_.eps),
                           static_cast<T>(b1),
                           static_cast<T>(b2),
                           static_cast<T>(1 - b1),
                           static_cast<T>(1 - b2)};
  dense_kernels<T>().adam_update(m.size(), k, g, m.data(), v.data(), p);
}

template <class T>
double squared_norm(const T* x, std::size_t n) {
  return dense_kernels<T>().squared_norm(x, n);
}

double clip_coefficient(double total_squared_norm, double max_norm) {
  return std::min(1.0, max_norm / (std::sqrt(total_squared_norm) + 1e-6));
}

template <class T>
void scale(T* x, std::size_t n, double factor) {
  if (factor == 1.0) return;
  const T f = static_cast<T>(factor);
  for (std::size_t i = 0; i < n; ++i) x[i] *= f;
}

template class Adam<float>;
template class Adam<double>;
template double squared_norm<float>(const float*, std::size_t);
template double squared_norm<double>(const double*, std::size_t);
template void scale<float>(float*, std::size_t, double);
template void scale<double>(double*, std::size_t, double);

}  // namespace tpgx::ppo
