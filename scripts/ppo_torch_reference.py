#!/usr/bin/python3
"""Reference numbers for the C++ PPO (core/ppo), computed by torch itself.

Run by hand, never by the build or CI (Debian 12: apt-get install python3-torch):

    /usr/bin/python3 scripts/ppo_torch_reference.py > tests/ppo/fixtures/torch_reference.json

It builds Stable-Baselines3 2.x's MlpPolicy shapes for the drone forest (separate policy and
value networks, 72-64-64-40 and 72-64-64-1, ReLU) in torch with fixed weights, and runs, on two
fixed minibatches, what SB3's PPO.train() runs for each: the categorical distribution of the
logits, the clipped surrogate, the value and entropy losses, the total loss, loss.backward(),
clip_grad_norm_ over every parameter and one torch.optim.Adam step (eps 1e-5). Every
intermediate value is written, in float32 (what training uses) and in float64 (a check of the
formulas with rounding out of the way). It also writes GAE over a rollout with a truncation and
a termination in the middle, computed by a plain loop that follows SB3's
RolloutBuffer.compute_returns_and_advantage. tests/ppo/test_ppo_torch.cpp reads the file.

Float64 values are written as Python's repr, float32 values as the shortest decimal that reads
back to the same float32 (numpy's repr), so every value reads back exactly.
"""

import json
import math
import sys

import numpy as np
import torch
import torch.nn.functional as F

OBS, HIDDEN, ACTIONS = 72, 64, 40
BATCH = 64
CONFIG = {
    "clip_range": 0.2,
    "ent_coef": 0.01,  # SB3's default is 0; a non-zero one checks the entropy gradient as well
    "vf_coef": 0.5,
    "max_grad_norm": 0.5,
    "learning_rate": 3e-4,
    "adam_beta1": 0.9,
    "adam_beta2": 0.999,
    "adam_eps": 1e-5,
    "normalize_advantage": True,
}


def linear_stack(sizes, rng):
    """Weights of a ReLU MLP: uniform in +-sqrt(3 / fan_in) (so activations stay O(1))."""
    layers = []
    for fan_in, fan_out in zip(sizes[:-1], sizes[1:]):
        bound = math.sqrt(3.0 / fan_in)
        layers.append({
            "weights": rng.uniform(-bound, bound, size=(fan_out, fan_in)),
            "bias": rng.uniform(-0.1, 0.1, size=fan_out),
        })
    return layers


class Mlp(torch.nn.Module):
    """A stack of nn.Linear with ReLU between them: SB3's mlp_extractor net plus its head."""

    def __init__(self, layers, dtype):
        super().__init__()
        self.linears = torch.nn.ModuleList()
        for layer in layers:
            out_size, in_size = layer["weights"].shape
            lin = torch.nn.Linear(in_size, out_size, dtype=dtype)
            with torch.no_grad():
                lin.weight.copy_(torch.tensor(layer["weights"], dtype=dtype))
                lin.bias.copy_(torch.tensor(layer["bias"], dtype=dtype))
            self.linears.append(lin)

    def forward(self, x):
        for i, lin in enumerate(self.linears):
            x = lin(x)
            if i + 1 < len(self.linears):
                x = torch.relu(x)
        return x


class Float32(float):
    """A float32 value, written by write_json as its shortest round-trip decimal."""


def as_list(t):
    t = t.detach().reshape(-1)
    if t.dtype == torch.float32:
        return [Float32(v) for v in t.tolist()]
    return [float(v) for v in t.tolist()]


def write_json(value, out):
    """json.dump with float32 values shortened (json's encoder would print their double)."""
    if isinstance(value, dict):
        out.write("{")
        for i, (k, v) in enumerate(value.items()):
            out.write(("," if i else "") + json.dumps(k) + ":")
            write_json(v, out)
        out.write("}")
    elif isinstance(value, (list, tuple)):
        out.write("[")
        for i, v in enumerate(value):
            if i:
                out.write(",")
            write_json(v, out)
        out.write("]")
    elif isinstance(value, Float32):
        out.write(repr(np.float32(value)).replace("np.float32(", "").rstrip(")"))
    else:
        out.write(json.dumps(value))


def net_json(net):
    """The network as tpg-explain's model file stores it (docs/ppo.md: weights row-major)."""
    sizes = [net.linears[0].in_features] + [lin.out_features for lin in net.linears]
    return {
        "sizes": sizes,
        "activation": "relu",
        "layers": [{"weights": [as_list(row) for row in lin.weight.detach()],
                    "bias": as_list(lin.bias)} for lin in net.linears],
    }


def net_grads(net):
    return [{"weights": [as_list(row) for row in lin.weight.grad],
             "bias": as_list(lin.bias.grad)} for lin in net.linears]


def make_minibatches(pi64, rng, count):
    """Observations in [0, 1] with some beams at exactly 1 (nothing in range), as the forest's;
    old log-probabilities set so that ratios fall on both sides of the clip range and inside it,
    away from its kinks; advantages and returns of the size seen in training."""
    batches = []
    for _ in range(count):
        obs = rng.uniform(0, 1, size=(BATCH, OBS))
        obs[rng.uniform(0, 1, size=obs.shape) < 0.3] = 1.0
        obs = obs.astype(np.float32).astype(np.float64)  # representable in float32
        actions = rng.integers(0, ACTIONS, size=BATCH)
        with torch.no_grad():
            logp = torch.log_softmax(pi64(torch.tensor(obs)), dim=-1).numpy()
        shifts = []
        while len(shifts) < BATCH:
            s = rng.uniform(-0.5, 0.5)
            r = math.exp(s)
            if abs(r - 0.8) > 0.02 and abs(r - 1.2) > 0.02:
                shifts.append(s)
        old = np.array([logp[k, a] - s for k, (a, s) in enumerate(zip(actions, shifts))])
        batches.append({
            "observations": obs,
            "actions": actions,
            "old_log_prob": old.astype(np.float32).astype(np.float64),
            "advantages": rng.normal(0.5, 2.0, size=BATCH).astype(np.float32).astype(np.float64),
            "returns": rng.normal(3.0, 10.0, size=BATCH).astype(np.float32).astype(np.float64),
        })
    return batches


def sb3_steps(layers_pi, layers_vf, batches, dtype):
    """SB3 PPO.train()'s inner loop body on each minibatch, in order, with one shared Adam."""
    pi, vf = Mlp(layers_pi, dtype), Mlp(layers_vf, dtype)
    params = list(pi.parameters()) + list(vf.parameters())
    optimizer = torch.optim.Adam(params, lr=CONFIG["learning_rate"],
                                 betas=(CONFIG["adam_beta1"], CONFIG["adam_beta2"]),
                                 eps=CONFIG["adam_eps"])
    steps = []
    for b in batches:
        obs = torch.tensor(b["observations"], dtype=dtype)
        actions = torch.tensor(b["actions"], dtype=torch.long)
        old_log_prob = torch.tensor(b["old_log_prob"], dtype=dtype)
        advantages = torch.tensor(b["advantages"], dtype=dtype)
        returns = torch.tensor(b["returns"], dtype=dtype)

        logits = pi(obs)
        values = vf(obs).flatten()
        dist = torch.distributions.Categorical(logits=logits)
        log_prob = dist.log_prob(actions)
        entropy = dist.entropy()
        if CONFIG["normalize_advantage"] and len(advantages) > 1:
            advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
        ratio = torch.exp(log_prob - old_log_prob)
        policy_loss_1 = advantages * ratio
        policy_loss_2 = advantages * torch.clamp(ratio, 1 - CONFIG["clip_range"],
                                                 1 + CONFIG["clip_range"])
        policy_loss = -torch.min(policy_loss_1, policy_loss_2).mean()
        clip_fraction = torch.mean((torch.abs(ratio - 1) > CONFIG["clip_range"]).to(dtype))
        value_loss = F.mse_loss(returns, values)
        entropy_loss = -torch.mean(entropy)
        loss = policy_loss + CONFIG["ent_coef"] * entropy_loss + CONFIG["vf_coef"] * value_loss
        with torch.no_grad():
            log_ratio = log_prob - old_log_prob
            approx_kl = torch.mean((torch.exp(log_ratio) - 1) - log_ratio)

        optimizer.zero_grad()
        loss.backward()
        grads_before = {"policy": net_grads(pi), "value": net_grads(vf)}
        total_norm = torch.nn.utils.clip_grad_norm_(params, CONFIG["max_grad_norm"])
        clip_coef = min(1.0, CONFIG["max_grad_norm"] / (float(total_norm) + 1e-6))
        optimizer.step()
        steps.append({
            "logits": as_list(logits),
            "values": as_list(values),
            "log_prob": as_list(log_prob),
            "entropy": as_list(entropy),
            "normalised_advantages": as_list(advantages),
            "ratio": as_list(ratio),
            "policy_loss": as_list(policy_loss)[0],
            "value_loss": as_list(value_loss)[0],
            "entropy_loss": as_list(entropy_loss)[0],
            "loss": as_list(loss)[0],
            "clip_fraction": as_list(clip_fraction)[0],
            "approx_kl": as_list(approx_kl)[0],
            "gradients": grads_before,
            "total_norm": as_list(total_norm)[0],
            "clip_coef": clip_coef,
            "parameters_after": {"policy": net_json(pi)["layers"], "value": net_json(vf)["layers"]},
        })
    return steps


def gae_reference(rng):
    """Two environments x 12 steps. Environment 0 is truncated at step 4 (its reward carries
    gamma * V(terminal observation), as SB3's collect_rollouts adds it) and terminated at step 9;
    environment 1 runs through. A plain loop in float64 after SB3's buffers.py: episode_starts
    of step t+1 are the dones of step t, and the last step looks at dones and last_values."""
    gamma, lam, n_envs, n_steps = 0.99, 0.95, 2, 12
    rewards = rng.normal(0.0, 1.0, size=(n_steps, n_envs))
    values = rng.normal(0.0, 2.0, size=(n_steps, n_envs))
    dones = np.zeros((n_steps, n_envs))
    terminal_value = 1.75
    rewards[4, 0] += gamma * terminal_value  # truncation: bootstrap from the terminal observation
    dones[4, 0] = 1.0
    dones[9, 0] = 1.0  # termination: no bootstrap
    last_values = np.array([0.6, -1.3])
    last_dones = np.array([0.0, 0.0])
    episode_starts = np.zeros((n_steps, n_envs))
    episode_starts[1:] = dones[:-1]
    advantages = np.zeros((n_steps, n_envs))
    last_gae_lam = np.zeros(n_envs)
    for step in reversed(range(n_steps)):
        if step == n_steps - 1:
            next_non_terminal = 1.0 - last_dones
            next_values = last_values
        else:
            next_non_terminal = 1.0 - episode_starts[step + 1]
            next_values = values[step + 1]
        delta = rewards[step] + gamma * next_values * next_non_terminal - values[step]
        last_gae_lam = delta + gamma * lam * next_non_terminal * last_gae_lam
        advantages[step] = last_gae_lam
    returns = advantages + values
    env_major = lambda a: [float(a[t, e]) for e in range(n_envs) for t in range(n_steps)]
    return {
        "gamma": gamma, "gae_lambda": lam, "n_envs": n_envs, "n_steps": n_steps,
        "rewards": env_major(rewards), "values": env_major(values),
        "done": [int(d) for d in env_major(dones)],
        "last_values": [float(v) for v in last_values],
        "advantages": env_major(advantages), "returns": env_major(returns),
    }


def main():
    rng = np.random.default_rng(20261215)
    layers_pi = linear_stack([OBS, HIDDEN, HIDDEN, ACTIONS], rng)
    layers_vf = linear_stack([OBS, HIDDEN, HIDDEN, 1], rng)
    # Start from float32 values so that both precisions start from the same numbers.
    for layer in layers_pi + layers_vf:
        layer["weights"] = layer["weights"].astype(np.float32).astype(np.float64)
        layer["bias"] = layer["bias"].astype(np.float32).astype(np.float64)
    batches = make_minibatches(Mlp(layers_pi, torch.float64), rng, 2)
    torch.set_num_threads(1)
    out = {
        "format": "tpg-explain-ppo-torch-reference",
        "version": 1,
        "generator": "scripts/ppo_torch_reference.py",
        "torch_version": torch.__version__,
        "config": CONFIG,
        "networks": {"policy": net_json(Mlp(layers_pi, torch.float32)),
                     "value": net_json(Mlp(layers_vf, torch.float32))},
        "minibatches": [{
            "observations": [[float(v) for v in row] for row in b["observations"]],
            "actions": [int(a) for a in b["actions"]],
            "old_log_prob": [float(v) for v in b["old_log_prob"]],
            "advantages": [float(v) for v in b["advantages"]],
            "returns": [float(v) for v in b["returns"]],
        } for b in batches],
        "float32": sb3_steps(layers_pi, layers_vf, batches, torch.float32),
        "float64": sb3_steps(layers_pi, layers_vf, batches, torch.float64),
        "gae": gae_reference(rng),
    }
    write_json(out, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
