#!/usr/bin/env python3
"""Notebook-style: load the bundled static50 agent, fly one episode, and ask why it took one
of its decisions (docs/python.md, docs/explain.md). Each block below is a notebook cell.

    PYTHONPATH=build/python python3 examples/python/explain_decision.py --seed 0
"""

import argparse
import pathlib
import sys

import numpy as np

import tpg_explain as tx

HERE = pathlib.Path(__file__).resolve().parent
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--env", default=HERE.parent / "envs" / "static50.json")
parser.add_argument("--agent", default=HERE.parent / "agents" / "static50.json")
parser.add_argument("--seed", type=int, default=0)
parser.add_argument("--step", type=int, default=None, help="default: the most fragile decision")
args = parser.parse_args()

# %% The agent and the forest
agent = tx.Agent.load(args.agent)
env = tx.ForestEnv(args.env)
print(f"agent {agent.hash[:12]}: {agent.n_teams} teams, {agent.n_programs} programs, "
      f"roots {agent.roots}")

# %% Fly one episode with the agent's decisions
obs, info = env.reset(seed=args.seed)
actions = []
while True:
    action = agent.act(obs)
    actions.append(action)
    obs, reward, terminated, truncated, info = env.step(action)
    if terminated or truncated:
        break
print(f"seed {args.seed}: {info['outcome']} after {info['step']} steps at "
      f"({info['x']:.2f}, {info['y']:.2f}) m, last reward {reward}")

# %% The same episode as a decision trace (it replays the forest: identical decisions)
trace = agent.trace(args.env, seed=args.seed)
assert [s["action"] for s in trace["steps"]] == actions
print(f"trace: {trace['steps_taken']} steps, outcome {trace['outcome']}")

# %% Why: the path, the bids, the beams that mattered and the thresholds
why = agent.why(trace, step=args.step)
state, action = why["state"], why["action"]
print(f"\nstep {why['step']}: UAV at ({state['x']:.2f}, {state['y']:.2f}), "
      f"chose {action['id']} \"{action['label']}\"")
for visit in why["path"]:
    print(f"  team {visit['team']} (margin {visit['margin']}):")
    for edge in visit["edges"]:
        mark = "  <- winner" if edge["edge"] == visit["winner"] else ""
        print(f"    edge {edge['edge']} P{edge['program']}: bid {edge['raw_bid']} -> "
              f"{edge['destination']}{mark}")
read = sorted(why["read_beams"], key=lambda b: -abs(b["shapley"]))
print(f"  read beams ({len(read)}), strongest first:")
for beam in read[:5]:
    print(f"    beam {beam['beam']:2d} at {beam['distance']:.2f} m: Shapley {beam['shapley']:+.4g}")
print(f"  every other beam: {why['unread_beams']['statement']}")
flips = [t for t in why["thresholds"] if t["crossings"]]
print(f"  thresholds: {len(flips)} of {len(why['thresholds'])} read beams can change the action "
      "alone (the others: no change within [0, 1])")
for t in flips[:5]:
    changes = [f"{c['direction']} at {c['threshold']:.4f} -> \"{c['new_action_label']}\""
               for c in t["crossings"]]
    print(f"    beam {t['beam']:2d} (now {t['value']:.4f}): " + "; ".join(changes))
print("  most fragile steps:", [(f["step"], f["margin"]) for f in why["fragile_steps"][:3]])

# %% The picture of that decision (render/'s trajectory image), as a numpy array
image = tx.render_trace(trace, step=why["step"], width=400, height=520)
print(f"\ntrajectory image: {image.shape} {image.dtype}, "
      f"{len(np.unique(image.reshape(-1, 3), axis=0))} colours")
sys.exit(0)
