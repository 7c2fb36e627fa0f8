#pragma once
// The PPO loss of SB3 (ppo.py train()) split by network, with its gradients:
//   loss = -mean(min(A r, A clip(r, 1 - c, 1 + c))) - ent_coef * mean(entropy)
//          + vf_coef * mean((returns - V)^2)
// where r = exp(log pi(a|s) - old log pi(a|s)) of a categorical over the logits.
#include <cstddef>

namespace tpgx::ppo {

struct PolicyLossStats {
  double loss = 0;           // the clipped surrogate and the entropy term, as in the total loss
  double entropy = 0;        // mean entropy of the batch
  double clip_fraction = 0;  // share of samples with |r - 1| > clip_range
  double approx_kl = 0;      // mean((r - 1) - log r), SB3's estimator
};

// logits: n_actions x n, column-major; advantages as they enter the loss (normalised or not).
// Writes dloss/dlogits to grad_logits (n_actions x n). ent_coef 0 skips the entropy gradient.
template <class T>
PolicyLossStats policy_loss(const T* logits, int n_actions, int n, const int* actions,
                            const T* old_log_prob, const T* advantages, double clip_range,
                            double ent_coef, T* grad_logits);

// Returns mean((returns - values)^2) (SB3's F.mse_loss, no 1/2); writes the gradient of
// vf_coef * that to grad_values.
template <class T>
double value_loss(const T* values, const T* returns, int n, double vf_coef, T* grad_values);

// (A - mean) / (std + 1e-8) with the N-1 standard deviation; unchanged when n < 2 (SB3 skips a
// batch of one).
template <class T>
void normalise_advantages(T* advantages, int n);

// log softmax of one column of logits into out (n_actions values).
template <class T>
void log_softmax(const T* logits, int n_actions, T* out);

}  // namespace tpgx::ppo
