"""Shared fixtures of the tpg_explain tests: where the repository's examples and the CLI are."""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("TPGX_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
ENVS = SOURCE / "examples" / "envs"
AGENTS = SOURCE / "examples" / "agents"
STATIC50 = ENVS / "static50.json"
DYNAMIC = ENVS / "dynamic.json"
AGENT50 = AGENTS / "static50.json"
PPO50 = AGENTS / "ppo_static50.json"


def cli_path():
    path = os.environ.get("TPGX_CLI_PATH")
    if not path or not os.path.exists(path):
        pytest.fail("TPGX_CLI_PATH must name the built tpg-explain (CTest sets it)")
    return path


def run_cli(*args):
    """Runs tpg-explain; returns its standard output (fails the test on a non-zero exit)."""
    done = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


def cli_json(*args):
    return json.loads(run_cli(*args))


def fixtures_dir():
    """The GEGELATI fixtures (../shared/fixtures/gegelati), or None where they are absent."""
    path = pathlib.Path(os.environ.get("TPGX_GEGELATI_FIXTURES")
                        or os.environ.get("TPGX_DEFAULT_FIXTURES")
                        or SOURCE.parent / "shared" / "fixtures" / "gegelati")
    if path.is_dir():
        return path
    if os.environ.get("TPGX_REQUIRE_FIXTURES") == "1":
        pytest.fail(f"TPGX_REQUIRE_FIXTURES=1 but the GEGELATI fixtures are not at {path}")
    return None


@pytest.fixture(scope="session")
def agent50():
    import tpg_explain
    return tpg_explain.Agent.load(AGENT50)
