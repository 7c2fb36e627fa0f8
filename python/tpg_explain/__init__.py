"""tpg_explain: tpg-explain's drone forest, TPG agents, PPO models and explanations in Python.

    import tpg_explain as tx
    env = tx.ForestEnv("examples/envs/static50.json")
    agent = tx.Agent.load("examples/agents/static50.json")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(agent.act(obs))

See docs/python.md. Every document (trace, why, stats, evaluation) is the CLI's JSON as dicts.
"""

try:
    import numpy as _numpy  # noqa: F401
    from . import _core  # noqa: F401
except ImportError as _error:  # the wrong interpreter, most often (docs/python.md)
    import sys as _sys

    raise ImportError(
        f"tpg_explain was built for @Python3_EXECUTABLE@ (Python @Python3_VERSION@) with numpy; "
        f"{_sys.executable} (Python {_sys.version.split()[0]}) cannot load it: {_error}"
    ) from _error

from ._core import Agent, ConfigError, PpoModel, action_label, forest_config, render_trace
from .envs import ForestEnv, VectorForestEnv
from .spaces import HAVE_GYMNASIUM

__version__ = "@PROJECT_VERSION@"

import_gegelati = Agent.import_gegelati

__all__ = [
    "Agent",
    "ConfigError",
    "ForestEnv",
    "HAVE_GYMNASIUM",
    "PpoModel",
    "VectorForestEnv",
    "action_label",
    "forest_config",
    "import_gegelati",
    "render_trace",
]
