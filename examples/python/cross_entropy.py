#!/usr/bin/env python3
"""A cross-entropy method in plain numpy on the vectorised forest (docs/python.md).

The policy is linear: its 4 scores (forward, left, back, right, at full speed) are
observation @ W + b, and it flies the highest. Each generation draws one parameter vector per
sub-environment from a diagonal Gaussian, plays one episode with each (all in one batched
VectorForestEnv, GIL released in C++), keeps the best 20% by return and refits the Gaussian.

    PYTHONPATH=build/python python3 examples/python/cross_entropy.py --generations 20
"""

import argparse
import pathlib
import sys
import time

import numpy as np

import tpg_explain as tx

HERE = pathlib.Path(__file__).resolve().parent
DIRECTIONS = np.array([9, 19, 29, 39])  # forward, left, back, right, each at 1.0 m/s


def play(venv, params, beams):
    """The PPO return of one episode per sub-environment, and whether it reached the goal."""
    n = venv.num_envs
    weights = params[:, : beams * 4].reshape(n, beams, 4)
    bias = params[:, beams * 4 :]
    obs, _ = venv.reset()
    returns = np.zeros(n)
    goals = np.zeros(n, dtype=bool)
    running = np.ones(n, dtype=bool)
    while running.any():
        scores = np.einsum("nk,nkd->nd", obs, weights) + bias
        obs, rewards, terminated, truncated, info = venv.step(DIRECTIONS[scores.argmax(axis=1)])
        returns += np.where(running, rewards, 0.0)
        goals |= running & (info["outcome"] == "goal")
        running &= ~(terminated | truncated)  # the next step autoresets: ignore it
    return returns, goals


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default=HERE.parent / "envs" / "static50.json")
    parser.add_argument("--generations", type=int, default=20)
    parser.add_argument("--population", type=int, default=64)
    parser.add_argument("--elite", type=float, default=0.2, help="share of the population kept")
    parser.add_argument("--max-steps", type=int, default=400, help="episode length cap")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args(argv)

    config = tx.forest_config(args.env)
    config["max_steps"] = args.max_steps
    beams = config["n_lidar_beams"]
    venv = tx.VectorForestEnv(config, args.population, threads=args.threads)
    rng = np.random.default_rng(args.seed)
    mean = np.zeros(beams * 4 + 4)
    mean[-4] = 1.0  # start by flying forward
    std = np.full(mean.shape, 0.5)
    elite = max(2, int(args.elite * args.population))
    start = time.perf_counter()
    for generation in range(args.generations):
        params = mean + std * rng.standard_normal((args.population, mean.size))
        # Every candidate of a generation flies the same forests, new ones each generation.
        venv.reset(seed=[1000 + generation * args.population + i for i in range(args.population)])
        returns, goals = play(venv, params, beams)
        best = params[np.argsort(returns)[-elite:]]
        mean, std = best.mean(axis=0), best.std(axis=0) + 0.02
        print(f"generation {generation:3d}: mean return {returns.mean():7.2f}, "
              f"best {returns.max():7.2f}, goals {goals.mean():5.1%}", flush=True)
    print(f"{args.generations} generations in {time.perf_counter() - start:.1f} s")

    # The mean policy on the study's evaluation forests 0..99.
    eval_env = tx.VectorForestEnv(config, 100, seeds=list(range(100)), threads=args.threads)
    returns, goals = play(eval_env, np.tile(mean, (100, 1)), beams)
    print(f"mean policy on forests 0..99: accuracy {goals.mean():.0%}, mean return {returns.mean():.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
