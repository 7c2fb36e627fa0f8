#!/usr/bin/env python3
"""Where and how agents crash: collisions in a forest's static part and among its moving rows,
the actions taken in the steps before each collision, and how often they are the teacher's
(a PPO model's greedy) choice. docs/results.md ("Where the agents crash") was made with it.

    PYTHONPATH=build/python python3 examples/python/where_agents_crash.py \
        examples/agents/dynamic.json examples/agents/ppo_dynamic.json --seeds 1000..1199
"""

import argparse
import collections
import json
import pathlib

import tpg_explain as tx

HERE = pathlib.Path(__file__).resolve().parent
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("agents", nargs="+", help="TPG agent or PPO model files")
parser.add_argument("--env", default=str(HERE.parent / "envs" / "dynamic.json"))
parser.add_argument("--seeds", default="1000..1199", help="forest seeds A..B")
parser.add_argument("--teacher", default=str(HERE.parent / "agents" / "ppo_dynamic.json"),
                    help="the PPO model whose greedy choices the actions are compared with")
parser.add_argument("--last", type=int, default=10, help="steps before a collision to count")
parser.add_argument("--static-part-agent", default=None,
                    help="an agent that flies while y < y_static_limit, the listed one after it "
                         "(an oracle switch on the UAV's y, to measure what each part costs)")
args = parser.parse_args()
first, last = (int(s) for s in args.seeds.split(".."))


def load_policy(path):
    with open(path) as f:
        is_ppo = json.load(f).get("format") == "tpg-explain-ppo-model"
    return tx.PpoModel.load(path) if is_ppo else tx.Agent.load(path)


env = tx.ForestEnv(args.env)
config = tx.forest_config(args.env)
static_limit = config["y_static_limit"]


def left_the_area(x, y):
    """The UAV's centre is outside x_lim x y_lim: a collision with the area's edge, not a tree."""
    return not (config["x_lim"]["min"] <= x <= config["x_lim"]["max"]
                and config["y_lim"]["min"] <= y <= config["y_lim"]["max"])

teacher = tx.PpoModel.load(args.teacher)
below = load_policy(args.static_part_agent) if args.static_part_agent else None
labels = env.action_labels
for path in args.agents:
    policy = load_policy(path)
    outcomes, parts = collections.Counter(), collections.Counter()
    before, teacher_before = collections.Counter(), collections.Counter()
    agreed = decisions = agreed_at_last = at_edge = 0
    final_x = 0.0
    for seed in range(first, last + 1):
        obs, info = env.reset(seed=seed)
        steps = []  # (action, the teacher's choice) of every step
        done = False
        while not done:
            acting = below if below is not None and info["y"] < static_limit else policy
            steps.append((int(acting.act(obs)), int(teacher.act(obs))))
            obs, _, terminated, truncated, info = env.step(steps[-1][0])
            done = terminated or truncated
        outcomes[info["outcome"]] += 1
        final_x += info["x"]
        agreed += sum(a == b for a, b in steps)
        decisions += len(steps)
        if info["outcome"] != "collision":
            continue
        parts["static part" if info["y"] < static_limit else "moving rows"] += 1
        at_edge += left_the_area(info["x"], info["y"])
        agreed_at_last += steps[-1][0] == steps[-1][1]
        for a, b in steps[-args.last:]:
            before[labels[a]] += 1
            teacher_before[labels[b]] += 1
    collisions = max(1, outcomes["collision"])
    name = f"{args.static_part_agent} then {path}" if below is not None else path
    print(f"{name}: goals {outcomes['goal']}, collisions {outcomes['collision']} "
          f"(static part {parts['static part']}, moving rows {parts['moving rows']}; "
          f"with the area's edge {at_edge}), truncations {outcomes['truncation']} on seeds "
          f"{args.seeds}; mean final x {final_x / (last - first + 1):.2f} m")
    print(f"  the teacher's choice: {100 * agreed / decisions:.1f}% of {decisions} decisions, "
          f"{100 * agreed_at_last / collisions:.0f}% of the last steps before a collision")
    top = lambda c: ", ".join(f"{k} {v}" for k, v in c.most_common(6))
    print(f"  in the {args.last} steps before its collisions: {top(before)}")
    print(f"  the teacher there: {top(teacher_before)}")
