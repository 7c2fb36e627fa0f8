"""The drone forest as Gymnasium-style environments (docs/python.md).

ForestEnv is one environment with Gymnasium 1.x's API; VectorForestEnv steps n of them as one
batch in C++ (GIL released, optional threads) with Gymnasium 1.x's default next-step autoreset.
Both run the project's simulator (core/forest/env.hpp) and return float64 observations.
"""

import numpy as np

from . import _core
from . import spaces


class ForestEnv(spaces.env_base()):
    """One drone-forest environment.

    config: a path to an env config JSON file, or a dict of its fields (defaults for the rest).
    reward: "ppo" (the study's per-step PPO reward) or "tpg" (0 until the last step, which gets
        the episode's TPG score: -25 collision, +100 goal, else y - goal_y).
    copy: True returns a new observation array per call; False returns a read-only view of the
        environment's own buffer (no new array), overwritten by the next step or reset.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, config, reward="ppo", render_mode=None, copy=True):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: must be None or 'rgb_array', got {render_mode!r}")
        self._core = _core.ForestEnvCore(config, reward, bool(copy))
        self.config = self._core.config
        self.reward = reward
        self.render_mode = render_mode
        self.observation_space = spaces.box(0.0, 1.0, (self._core.observation_size,), np.float64)
        self.action_space = spaces.discrete(self.config["nb_actions"])

    def reset(self, *, seed=None, options=None):
        """Starts an episode: forest `seed`, or (seed None) the next forest of the seed stream.

        Returns (observation, info). info: seed, step, time, x, y, vx, vy, tpg_score, outcome.
        """
        return self._core.reset(seed, options)

    def step(self, action):
        """Returns (observation, reward, terminated, truncated, info).

        terminated: collision or goal; truncated: max_steps reached. info adds action and
        action_label to reset's keys; info["outcome"] is "running", "collision", "goal" or
        "truncation", as traces name it.
        """
        return self._core.step(action)

    def render(self, width=0, height=0):
        """The episode so far as an (height, width, 3) uint8 RGB array (render/'s picture)."""
        return self._core.render(width, height)

    def close(self):
        pass

    def trees(self):
        """The current trees as an (k, 4) array of x, y, r, vx (metres, m/s), sorted by y."""
        return self._core.trees()

    @property
    def action_labels(self):
        return self._core.action_labels

    @property
    def episode_actions(self):
        """The actions taken since the last reset."""
        return self._core.episode_actions


try:  # Gymnasium >= 1.1 names its autoreset modes
    from gymnasium.vector import AutoresetMode as _AutoresetMode

    _NEXT_STEP = _AutoresetMode.NEXT_STEP
except ImportError:
    _NEXT_STEP = "next_step"


class VectorForestEnv(spaces.vector_env_base()):
    """n drone-forest environments stepped as one batch.

    seeds: the starting seed of each sub-environment's stream (default 0 .. n-1).
    threads: C++ threads sharing a step (1: the calling thread only).
    copy: True (Gymnasium's default) returns new arrays per call; False returns read-only views
        of the batch's buffers (observations, rewards, flags and info arrays), made once and
        overwritten by the next call: no allocation per step.

    Autoreset is Gymnasium 1.x's default, next-step: when sub-environment i terminates or
    truncates, that step returns its last observation; the next step() ignores actions[i], resets
    it to the next forest of its stream and returns the new first observation with reward 0,
    terminated and truncated False (info["_action"][i] False).
    """

    metadata = {"render_modes": [], "autoreset_mode": _NEXT_STEP}

    def __init__(self, config, n, seeds=None, reward="ppo", threads=1, copy=True):
        self._core = _core.VectorForestEnvCore(config, n, seeds, reward, threads, bool(copy))
        self.config = self._core.config
        self.reward = reward
        self.num_envs = self._core.num_envs
        beams, actions = self._core.observation_size, self.config["nb_actions"]
        self.single_observation_space = spaces.box(0.0, 1.0, (beams,), np.float64)
        self.single_action_space = spaces.discrete(actions)
        self.observation_space = spaces.box(0.0, 1.0, (self.num_envs, beams), np.float64)
        self.action_space = spaces.multi_discrete([actions] * self.num_envs)

    def reset(self, *, seed=None, options=None):
        """seed: None (each stream's next forest; the first reset plays the streams' starting
        seeds), an int s (sub-environment i plays s + i) or a list of n seeds."""
        return self._core.reset(seed, options)

    def step(self, actions):
        """actions: n integers. Returns (observations (n, beams), rewards, terminated, truncated,
        info), info holding one array per key (Gymnasium's vector info)."""
        return self._core.step(actions)

    def close(self, **kwargs):
        pass

    @property
    def threads(self):
        return self._core.threads

    @property
    def action_labels(self):
        return self._core.action_labels
