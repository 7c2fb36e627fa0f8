"""Observation and action spaces: Gymnasium's when gymnasium is importable, else small stand-ins
with the same fields (shape, dtype, low, high, n, nvec), sample() and contains().

Nothing in tpg_explain requires gymnasium; with it installed, the environments' spaces are
gymnasium.spaces objects and ForestEnv is a gymnasium.Env, so Gymnasium's wrappers accept it.
"""

import numpy as np

try:  # pragma: no cover - depends on the machine
    import gymnasium as _gymnasium
    from gymnasium import spaces as _gym_spaces
except ImportError:  # gymnasium is not a Debian package: the stand-ins below are used
    _gymnasium = None
    _gym_spaces = None

HAVE_GYMNASIUM = _gym_spaces is not None


class _Space:
    """What every stand-in has: its own random generator for sample()."""

    def __init__(self, seed=None):
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x):
        return self.contains(x)


class Box(_Space):
    """A box of real vectors, as gymnasium.spaces.Box: low <= x <= high elementwise."""

    def __init__(self, low, high, shape, dtype=np.float64, seed=None):
        super().__init__(seed)
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)

    def sample(self):
        return self.np_random.uniform(self.low, self.high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))


    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class Discrete(_Space):
    """The integers 0 .. n-1, as gymnasium.spaces.Discrete."""

    def __init__(self, n, seed=None):
        super().__init__(seed)
        self.n = int(n)
        self.start = 0
        self.shape = ()
        self.dtype = np.dtype(np.int64)

    def sample(self):
        return np.int64(self.np_random.integers(self.n))

    def contains(self, x):
        try:
            value = int(x) if np.asarray(x).dtype.kind in "iu" else None
        except TypeError:
            return False
        return value is not None and 0 <= value < self.n


    def __repr__(self):
        return f"Discrete({self.n})"


class MultiDiscrete(_Space):
    """One Discrete per element of nvec (a vector environment's actions)."""

    def __init__(self, nvec, seed=None):
        super().__init__(seed)
        self.nvec = np.asarray(nvec, dtype=np.int64)
        self.shape = self.nvec.shape
        self.dtype = np.dtype(np.int64)

    def sample(self):
        return self.np_random.integers(self.nvec).astype(np.int64)

    def contains(self, x):
        x = np.asarray(x)
        return (x.shape == self.shape and x.dtype.kind in "iu"
                and bool(np.all(x >= 0)) and bool(np.all(x < self.nvec)))


    def __repr__(self):
        return f"MultiDiscrete({self.nvec.tolist()})"


def box(low, high, shape, dtype=np.float64):
    if HAVE_GYMNASIUM:
        return _gym_spaces.Box(low=low, high=high, shape=tuple(shape), dtype=dtype)
    return Box(low, high, shape, dtype)


def discrete(n):
    if HAVE_GYMNASIUM:
        return _gym_spaces.Discrete(n)
    return Discrete(n)


def multi_discrete(nvec):
    if HAVE_GYMNASIUM:
        return _gym_spaces.MultiDiscrete(nvec)
    return MultiDiscrete(nvec)


def env_base():
    """gymnasium.Env when gymnasium is importable, else object."""
    return _gymnasium.Env if HAVE_GYMNASIUM else object


def vector_env_base():
    """gymnasium.vector.VectorEnv when gymnasium is importable, else object."""
    if HAVE_GYMNASIUM:
        return _gymnasium.vector.VectorEnv
    return object
