#!/usr/bin/env python3
"""Simulator steps per second from Python, against the C++ `tpg-explain bench sim` figure.

The workload is bench sim's: uniformly random actions, a new forest at every episode end
(ForestEnv: reset() after terminated/truncated; VectorForestEnv: its autoreset). Each figure is
the median of --repeats runs of --seconds each (wall clock). A benchmark, not a test: run it
on a quiet machine and quote the medians (docs/python.md).

    PYTHONPATH=build/python python3 python/benchmarks/env_steps.py \
        --env examples/envs/static50.json --cli build/cli/tpg-explain
"""

import argparse
import statistics
import subprocess
import sys
import time

import numpy as np

import tpg_explain as tx


def single_env_rate(config, seconds):
    env = tx.ForestEnv(config)
    env.reset(seed=0)
    actions = np.random.default_rng(0).integers(0, 40, size=1 << 16).tolist()
    steps, mask = 0, len(actions) - 1
    step, reset = env.step, env.reset
    start = time.perf_counter()
    deadline = start + seconds
    while True:
        for _ in range(4096):
            _, _, terminated, truncated, _ = step(actions[steps & mask])
            steps += 1
            if terminated or truncated:
                reset()
        now = time.perf_counter()
        if now >= deadline:
            return steps / (now - start)


def vector_env_rate(config, n, threads, copy, seconds):
    venv = tx.VectorForestEnv(config, n, threads=threads, copy=copy)
    venv.reset(seed=0)
    block = list(np.random.default_rng(0).integers(0, 40, size=(256, n)))
    calls = 0
    step = venv.step
    start = time.perf_counter()
    deadline = start + seconds
    while True:
        for row in block:
            step(row)
        calls += len(block)
        now = time.perf_counter()
        if now >= deadline:
            return calls * n / (now - start)


def cli_rate(cli, env, seconds):
    out = subprocess.run([cli, "bench", "sim", "--env", env, "--seconds", str(seconds)],
                         capture_output=True, text=True, check=True).stdout
    return float(next(line.split()[1] for line in out.splitlines()
                      if line.startswith("steps_per_second:")))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", required=True, help="env config JSON")
    parser.add_argument("--cli", help="tpg-explain, for the C++ bench sim reference")
    parser.add_argument("--n", type=int, default=64, help="vector environment size")
    parser.add_argument("--threads", type=int, nargs="+", default=[1], help="vector env threads")
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)

    cases = [("ForestEnv, one step() per step", lambda: single_env_rate(args.env, args.seconds))]
    for threads in args.threads:
        for copy in (True, False):
            cases.append((f"VectorForestEnv n={args.n}, threads={threads}, copy={copy}",
                          lambda t=threads, c=copy: vector_env_rate(args.env, args.n, t, c,
                                                                    args.seconds)))
    if args.cli:
        cases.append(("C++ tpg-explain bench sim (1 thread)",
                      lambda: cli_rate(args.cli, args.env, args.seconds)))
    # Interleaved repeats, so that a change of machine load hits every case alike.
    rates = {name: [] for name, _ in cases}
    for _ in range(args.repeats):
        for name, run in cases:
            rates[name].append(run())
    reference = statistics.median(rates[cases[-1][0]]) if args.cli else None
    print(f"env: {args.env}; {args.repeats} runs of {args.seconds} s each, medians")
    for name, values in rates.items():
        median = statistics.median(values)
        ratio = f"  ({median / reference:.2f} x bench sim)" if reference else ""
        print(f"{name:45s} {median / 1e6:8.3f} M steps/s{ratio}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
