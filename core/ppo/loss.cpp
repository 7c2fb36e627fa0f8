#include "core/ppo/loss.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tpgx::ppo {

template <class T>
void log_softmax(const T* z, int k, T* out) {
  const T top = *std::max_element(z, z + k);
  T sum = 0;
  for (int j = 0; j < k; ++j) sum += std::exp(z[j] - top);
  const T log_norm = top + std::log(sum);
  for (int j = 0; j < k; ++j) out[j] = z[j] - log_norm;
}

template <class T>
PolicyLossStats policy_loss(const T* logits, int k, int n, const int* actions,
                            const T* old_log_prob, const T* advantages, double clip_range,
                            double ent_coef, T* grad) {
  PolicyLossStats s;
  const T lo = static_cast<T>(1 - clip_range), hi = static_cast<T>(1 + clip_range);
  const T inv_n = T(1) / static_cast<T>(n);
  const T ent_scale = static_cast<T>(ent_coef) * inv_n;
  double surrogate = 0, entropy = 0, clipped = 0, kl = 0;
  for (int i = 0; i < n; ++i) {
    const T* z = logits + static_cast<std::ptrdiff_t>(i) * k;
    T* g = grad + static_cast<std::ptrdiff_t>(i) * k;
    // One exp per logit: g holds exp(z - max) first, then the gradient.
    const T top = *std::max_element(z, z + k);
    T sum = 0;
    for (int j = 0; j < k; ++j) sum += g[j] = std::exp(z[j] - top);
    const T log_norm = top + std::log(sum), inv_sum = T(1) / sum;
    const int a = actions[i];
    const T log_ratio = (z[a] - log_norm) - old_log_prob[i];
    const T ratio = std::exp(log_ratio);
    const T adv = advantages[i];
    const T unclipped = adv * ratio, bounded = adv * std::clamp(ratio, lo, hi);
    surrogate += std::min(unclipped, bounded);
    clipped += std::abs(ratio - T(1)) > static_cast<T>(clip_range);
    kl += (ratio - T(1)) - log_ratio;
    // d(-min)/dr: the unclipped branch carries -A (ties included, as torch splits them evenly
    // between two equal branches); the clipped branch is flat outside [lo, hi].
    const T d_logp = (unclipped <= bounded ? -adv * inv_n : T(0)) * ratio;
    T h = 0;
    for (int j = 0; j < k; ++j) h -= g[j] * inv_sum * (z[j] - log_norm);
    entropy += h;
    for (int j = 0; j < k; ++j) {
      const T p = g[j] * inv_sum;
      g[j] = -d_logp * p;
      // d(-H)/dz_j = p_j (log p_j + H)
      if (ent_coef != 0) g[j] += ent_scale * p * ((z[j] - log_norm) + h);
    }
    g[a] += d_logp;
  }
  s.entropy = entropy / n;
  s.loss = -surrogate / n - ent_coef * s.entropy;
  s.clip_fraction = clipped / n;
  s.approx_kl = kl / n;
  return s;
}

template <class T>
double value_loss(const T* values, const T* returns, int n, double vf_coef, T* grad) {
  double sum = 0;
  const T scale = static_cast<T>(2 * vf_coef / n);
  for (int i = 0; i < n; ++i) {
    const T e = values[i] - returns[i];
    sum += static_cast<double>(e) * e;
    grad[i] = scale * e;
  }
  return sum / n;
}

template <class T>
void normalise_advantages(T* a, int n) {
  if (n < 2) return;
  double mean = 0;
  for (int i = 0; i < n; ++i) mean += a[i];
  mean /= n;
  double var = 0;
  for (int i = 0; i < n; ++i) var += (a[i] - mean) * (a[i] - mean);
  const double scale = 1.0 / (std::sqrt(var / (n - 1)) + 1e-8);
  for (int i = 0; i < n; ++i) a[i] = static_cast<T>((a[i] - mean) * scale);
}

#define TPGX_PPO_LOSS(T)                                                                      \
  template void log_softmax<T>(const T*, int, T*);                                            \
  template PolicyLossStats policy_loss<T>(const T*, int, int, const int*, const T*, const T*, \
                                          double, double, T*);                                \
  template double value_loss<T>(const T*, const T*, int, double, T*);                         \
  template void normalise_advantages<T>(T*, int);
TPGX_PPO_LOSS(float)
TPGX_PPO_LOSS(double)
#undef TPGX_PPO_LOSS

}  // namespace tpgx::ppo
