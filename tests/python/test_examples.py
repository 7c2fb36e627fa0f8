"""The examples in examples/python/ and the benchmark script run (small budgets; nothing timed)."""

import os
import subprocess
import sys

from conftest import SOURCE, STATIC50, cli_path


def run(*args):
    done = subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True,
                          env=dict(os.environ), timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_cross_entropy_example():
    out = run(SOURCE / "examples/python/cross_entropy.py", "--generations", 2, "--population", 8,
              "--max-steps", 60)
    assert "generation   1:" in out and "mean policy on forests 0..99: accuracy" in out


def test_explain_decision_example():
    out = run(SOURCE / "examples/python/explain_decision.py", "--seed", 0)
    assert "seed 0: goal" in out and "read beams" in out and "trajectory image: (520, 400, 3)" in out
    out = run(SOURCE / "examples/python/explain_decision.py", "--seed", 1, "--step", 4)
    assert "step 4:" in out


def test_benchmark_script_runs():
    out = run(SOURCE / "python/benchmarks/env_steps.py", "--env", STATIC50, "--seconds", 0.05,
              "--repeats", 1, "--n", 4, "--threads", 1, 2, "--cli", cli_path())
    assert "VectorForestEnv n=4, threads=2, copy=False" in out and "x bench sim" in out


def test_where_agents_crash_example():
    agents = SOURCE / "examples/agents"
    out = run(SOURCE / "examples/python/where_agents_crash.py", agents / "dynamic.json",
              agents / "ppo_dynamic.json", "--seeds", "1000..1019")
    lines = out.splitlines()
    assert lines[0].startswith(f"{agents / 'dynamic.json'}: goals ") and "moving rows" in lines[0]
    assert "with the area's edge " in lines[0] and "mean final x " in lines[0]
    # The teacher's own choices are always the teacher's.
    assert "the teacher's choice: 100.0% of" in out
    out = run(SOURCE / "examples/python/where_agents_crash.py", agents / "dynamic.json",
              "--seeds", "1000..1009", "--static-part-agent", agents / "static100.json")
    assert f"{agents / 'static100.json'} then {agents / 'dynamic.json'}: goals" in out


def test_reactive_rule_example():
    out = run(SOURCE / "examples/python/reactive_rule.py", "--choose-on", "1000..1001",
              "--report-on", "1002..1004")
    assert "grid search on 1000..1001: the five best of 72 settings" in out
    best = [line for line in out.splitlines() if line.startswith("the best on 1002..1004: ")]
    assert len(best) == 1 and "%" in best[0], out
    # The rule reads one scan of 72 beams: a forest with more inputs is refused by name.
    done = subprocess.run([sys.executable, str(SOURCE / "examples/python/reactive_rule.py"),
                           "--env", str(SOURCE / "examples/envs/dynamic_sectors.json")],
                          capture_output=True, text=True, env=dict(os.environ), timeout=600)
    assert done.returncode == 2 and "dynamic_sectors.json" in done.stderr and "84 inputs" in done.stderr
