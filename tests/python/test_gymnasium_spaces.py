"""With gymnasium importable, the environments use its spaces and base classes. Gymnasium is not
a Debian package, so a minimal stand-in module (the attributes tpg_explain touches) checks the
import path; without gymnasium the package's own spaces are used (the other tests)."""

import os
import subprocess
import sys
import textwrap

import pytest

import tpg_explain as tx
from conftest import STATIC50

STUB = textwrap.dedent('''
    class Env:
        pass
''')
SPACES = textwrap.dedent('''
    class Box:
        def __init__(self, low, high, shape, dtype):
            self.low, self.high, self.shape, self.dtype = low, high, shape, dtype
    class Discrete:
        def __init__(self, n):
            self.n = n
    class MultiDiscrete:
        def __init__(self, nvec):
            self.nvec = nvec
''')
VECTOR = textwrap.dedent('''
    import enum
    class VectorEnv:
        pass
    class AutoresetMode(enum.Enum):
        NEXT_STEP = "NextStep"
''')


def test_gymnasium_spaces_and_bases_when_importable(tmp_path):
    package = tmp_path / "gymnasium"
    package.mkdir()
    (package / "__init__.py").write_text(STUB + "from . import spaces, vector\n")
    (package / "spaces.py").write_text(SPACES)
    (package / "vector.py").write_text(VECTOR)
    check = textwrap.dedent(f'''
        import gymnasium, tpg_explain as tx
        assert tx.HAVE_GYMNASIUM
        env = tx.ForestEnv({str(STATIC50)!r})
        assert isinstance(env, gymnasium.Env)
        assert isinstance(env.observation_space, gymnasium.spaces.Box)
        assert env.observation_space.shape == (72,) and env.action_space.n == 40
        venv = tx.VectorForestEnv({str(STATIC50)!r}, 3)
        assert isinstance(venv, gymnasium.vector.VectorEnv)
        assert venv.metadata["autoreset_mode"] is gymnasium.vector.AutoresetMode.NEXT_STEP
        assert isinstance(venv.action_space, gymnasium.spaces.MultiDiscrete)
        obs, info = env.reset(seed=0)
        print("ok")
    ''')
    path = os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")])
    done = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=path))
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr


def test_own_spaces_without_gymnasium():
    if tx.HAVE_GYMNASIUM:
        pytest.skip("gymnasium is installed: the test above checks its path")
    env = tx.ForestEnv(STATIC50)
    assert type(env.observation_space).__module__ == "tpg_explain.spaces"
    assert type(env).__mro__[1] is object
