"""The documented offline install (docs/python.md): a virtual environment that sees Debian's
numpy, and pip installing the built package without network or build isolation."""

import os
import pathlib
import subprocess
import sys

import pytest


def test_offline_install_into_a_venv(tmp_path):
    built = pathlib.Path(os.environ["TPGX_PYTHON_DIR"])
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", venv], check=True)
    pip = [venv / "bin" / "python", "-m", "pip", "--disable-pip-version-check", "--no-cache-dir"]
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    wheel_dir = tmp_path / "wheels"
    done = subprocess.run([*pip, "wheel", "--no-index", "--no-build-isolation", "--no-deps",
                           "-w", wheel_dir, built], capture_output=True, text=True, env=env)
    if done.returncode != 0 and "No module named 'wheel'" in done.stderr:
        pytest.fail("python3-wheel is missing (scripts/install-deps.sh installs it)")
    assert done.returncode == 0, done.stdout + done.stderr
    wheels = list(wheel_dir.glob("tpg_explain-*.whl"))
    assert len(wheels) == 1 and "-none-any" not in wheels[0].name  # tagged for this platform
    done = subprocess.run([*pip, "install", "--no-index", wheels[0]], capture_output=True,
                          text=True, env=env)
    assert done.returncode == 0, done.stdout + done.stderr
    check = ("import tpg_explain as tx; e = tx.ForestEnv({}); o, i = e.reset(seed=0); "
             "print(tx.__file__, o.shape, tx.__version__)")
    done = subprocess.run([venv / "bin" / "python", "-c", check], capture_output=True, text=True,
                          env=env, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert str(venv) in done.stdout and "(72,)" in done.stdout
