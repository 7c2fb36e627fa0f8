#include "core/ppo/minibatch.hpp"

namespace tpgx::ppo {

template <class T>
SideGradient policy_gradient(Mlp<T>& policy, const PolicyBatch<T>& b, const PpoConfig& c,
                             T* grad_logits, T* grad) {
  if (c.normalize_advantage) normalise_advantages(b.advantages, b.n);
  const T* logits = policy.forward(b.x, b.n);
  SideGradient g;
  g.policy = policy_loss(logits, policy.outputs(), b.n, b.actions, b.old_log_prob, b.advantages,
                         c.clip_range, c.ent_coef, grad_logits);
  policy.backward(grad_logits, grad);
  g.squared_norm = squared_norm(grad, policy.parameter_count());
  return g;
}

template <class T>
SideGradient value_gradient(Mlp<T>& value, const ValueBatch<T>& b, const PpoConfig& c,
                            T* grad_values, T* grad) {
  const T* v = value.forward(b.x, b.n);
  SideGradient g;
  g.value_loss = value_loss(v, b.returns, b.n, c.vf_coef, grad_values);
  value.backward(grad_values, grad);
  g.squared_norm = squared_norm(grad, value.parameter_count());
  return g;
}

template <class T>
void apply_gradient(Mlp<T>& net, Adam<T>& adam, T* grad, double total_squared_norm,
                    double max_grad_norm) {
  scale(grad, net.parameter_count(), clip_coefficient(total_squared_norm, max_grad_norm));
  adam.step(net.parameters(), grad);
}

#define TPGX_PPO_MINIBATCH(T)                                                                    \
  template SideGradient policy_gradient<T>(Mlp<T>&, const PolicyBatch<T>&, const PpoConfig&, T*, \
                                           T*);                                                  \
  template SideGradient value_gradient<T>(Mlp<T>&, const ValueBatch<T>&, const PpoConfig&, T*,   \
                                          T*);                                                   \
  template void apply_gradient<T>(Mlp<T>&, Adam<T>&, T*, double, double);
TPGX_PPO_MINIBATCH(float)
TPGX_PPO_MINIBATCH(double)
#undef TPGX_PPO_MINIBATCH

}  // namespace tpgx::ppo
