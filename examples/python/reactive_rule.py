#!/usr/bin/env python3
"""A reactive rule written by hand, as a yardstick for learned agents: fly forward while the
beams ahead see nothing within a threshold, else dodge sideways toward the side whose beams see
more free space. Its four numbers are chosen by a grid search on one set of forests and the rule
is then flown on another. docs/results.md (issue 22, "A rule written by hand") was made with it.

    PYTHONPATH=build/python python3 examples/python/reactive_rule.py \
        --choose-on 1000..1099 --report-on 1000..1499
"""

import argparse
import itertools
import pathlib

import numpy as np

import tpg_explain as tx

HERE = pathlib.Path(__file__).resolve().parent
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--env", default=str(HERE.parent / "envs" / "dynamic.json"))
parser.add_argument("--choose-on", default="1000..1099", help="forest seeds A..B of the grid search")
parser.add_argument("--report-on", default="1000..1499", help="forest seeds A..B flown at the end")
args = parser.parse_args()


def seed_range(text):
    first, last = (int(s) for s in text.split(".."))
    if last < first:
        parser.error(f"empty seed range {text}")
    return range(first, last + 1)


env = tx.ForestEnv(args.env)
labels = env.action_labels


def action(direction, speed):
    """The action id of e.g. ("left", 1.0), from the environment's own labels."""
    return labels.index(f"{direction} {speed:.1f} m/s")


beams = env.observation_space.shape[0]
if beams != 72:
    parser.error(f"{args.env}: the rule reads the 72 beams of one scan, this forest gives {beams} inputs")
FORWARD = 18  # beam 18 points along +y (beam i at 5 i degrees from +x)


def fly(threshold, half_width, forward_speed, dodge_speed, seeds):
    """Accuracy (goals / episodes) of the rule on `seeds`."""
    fwd = action("fwd", forward_speed)
    left, right = action("left", dodge_speed), action("right", dodge_speed)
    goals = 0
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        while True:
            if obs[FORWARD - half_width:FORWARD + half_width + 1].min() > threshold:
                a = fwd
            else:
                free_left = obs[FORWARD + 1:FORWARD + 22].mean()
                free_right = np.r_[obs[:FORWARD], obs[66:]].mean()
                a = left if free_left >= free_right else right
            obs, _, terminated, truncated, info = env.step(a)
            if terminated or truncated:
                break
        goals += info["outcome"] == "goal"
    return goals / len(seeds)


grid = itertools.product([0.2, 0.25, 0.3, 0.35], [1, 2, 3], [0.6, 0.8, 1.0], [0.5, 1.0])
choose = seed_range(args.choose_on)
scored = sorted(((fly(*g, choose), g) for g in grid), key=lambda r: -r[0])
print(f"grid search on {args.choose_on}: the five best of {len(scored)} settings "
      "(threshold, half width in beams, forward m/s, dodge m/s):")
for accuracy, g in scored[:5]:
    print(f"  {accuracy:.1%}  {g}")
best = scored[0][1]
print(f"the best on {args.report_on}: {fly(*best, seed_range(args.report_on)):.1%}  {best}")
