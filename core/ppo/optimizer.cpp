#include "core/ppo/optimizer.hpp"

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
  const T step_size = static_cast<T>(settings_.learning_rate / (1 - std::pow(b1, t)));
  const T bc2_sqrt = static_cast<T>(std::sqrt(1 - std::pow(b2, t)));
  const T eps = static_cast<T>(settings_.eps), tb1 = static_cast<T>(b1), tb2 = static_cast<T>(b2);
  const T cb1 = static_cast<T>(1 - b1), cb2 = static_cast<T>(1 - b2);
  const std::size_t n = m.size();
  T* mm = m.data();
  T* vv = v.data();
  for (std::size_t i = 0; i < n; ++i) {
    mm[i] = tb1 * mm[i] + cb1 * g[i];
    vv[i] = tb2 * vv[i] + cb2 * g[i] * g[i];
    p[i] -= step_size * mm[i] / (std::sqrt(vv[i]) / bc2_sqrt + eps);
  }
}

template <class T>
double squared_norm(const T* x, std::size_t n) {
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) s += static_cast<double>(x[i]) * x[i];
  return s;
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
