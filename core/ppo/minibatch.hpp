#pragma once
// One minibatch step of SB3's PPO.train(), split by network as the trainer runs it: the policy
// side's and the value side's gradients (each on its own thread, sharing nothing), then, once the
// global norm of both is known, clipping and an Adam step per network. The trainer and the torch
// reference test (tests/ppo/test_ppo_torch.cpp) run exactly these functions.
#include <cstddef>

#include "core/ppo/config.hpp"
#include "core/ppo/loss.hpp"
#include "core/ppo/mlp.hpp"
#include "core/ppo/optimizer.hpp"

namespace tpgx::ppo {

// A minibatch of n samples, sample-major (observation k at x + k * inputs).
template <class T>
struct PolicyBatch {
  const T* x = nullptr;
  const int* actions = nullptr;
  const T* old_log_prob = nullptr;
  T* advantages = nullptr;  // raw; normalised in place when the config says so
  int n = 0;
};

template <class T>
struct ValueBatch {
  const T* x = nullptr;
  const T* returns = nullptr;
  int n = 0;
};

struct SideGradient {
  double squared_norm = 0;  // of this network's gradient, for the global norm
  PolicyLossStats policy;   // policy side: the loss statistics
  double value_loss = 0;    // value side: mean squared error (without vf_coef)
};

// Writes d(policy terms of the loss)/d(policy parameters) to grad (parameter_count() values);
// grad_logits is scratch of outputs() x n.
template <class T>
SideGradient policy_gradient(Mlp<T>& policy, const PolicyBatch<T>& batch, const PpoConfig& config,
                             T* grad_logits, T* grad);
// Writes d(vf_coef * value loss)/d(value parameters) to grad; grad_values is scratch of n.
template <class T>
SideGradient value_gradient(Mlp<T>& value, const ValueBatch<T>& batch, const PpoConfig& config,
                            T* grad_values, T* grad);
// clip_grad_norm_ over both networks (total_squared_norm is the sum of both sides') and one Adam
// step of this network.
template <class T>
void apply_gradient(Mlp<T>& net, Adam<T>& adam, T* grad, double total_squared_norm,
                    double max_grad_norm);

}  // namespace tpgx::ppo
