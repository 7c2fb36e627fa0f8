"""The Python layer gives the CLI's figures and documents exactly: the same functions run
underneath, and every document is the CLI's JSON."""

import json

import numpy as np
import pytest

import tpg_explain as tx
from conftest import AGENT50, AGENTS, DYNAMIC, PPO50, STATIC50, cli_json, run_cli


def python_eval_loop(act, config, seeds):
    """The study's metrics written as a plain Python loop over ForestEnv."""
    env = tx.ForestEnv(config)
    episodes = []
    for seed in seeds:
        obs, info = env.reset(seed=seed)
        ppo_return = 0.0
        terminated = truncated = False
        while not (terminated or truncated):
            obs, reward, terminated, truncated, info = env.step(act(obs))
            ppo_return += reward
        episodes.append({"seed": seed, "outcome": info["outcome"], "final_y": info["y"],
                         "steps": info["step"], "tpg_score": info["tpg_score"],
                         "ppo_return": ppo_return})
    goals = sum(e["outcome"] == "goal" for e in episodes)
    final_y = 0.0
    for e in episodes:
        final_y += e["final_y"]
    return goals / len(episodes), final_y / len(episodes), episodes


def test_python_loop_reproduces_cli_eval_of_the_bundled_agent(agent50):
    cli = cli_json("eval", AGENT50, "--env", STATIC50, "--json", "--threads", 2)
    accuracy, mean_final_y, episodes = python_eval_loop(agent50.act, STATIC50, range(100))
    assert accuracy == cli["accuracy"]  # exactly: the same episodes
    assert mean_final_y == cli["mean_final_y"]
    assert episodes == cli["episodes"]
    assert accuracy >= 0.9  # the bundled static50 agent (98% in README)


def test_agent_evaluate_is_the_cli_document(agent50):
    cli = cli_json("eval", AGENT50, "--env", STATIC50, "--seeds", "10..49", "--json")
    del cli["agent"], cli["env"]
    assert agent50.evaluate(STATIC50, seeds="10..49", threads=2) == cli
    assert agent50.evaluate(STATIC50, seeds=range(10, 50)) == cli
    assert agent50.evaluate(STATIC50, seeds=(10, 49)) == cli


def test_dynamic_agent_evaluate_is_the_cli_document():
    agent = tx.Agent.load(AGENTS / "dynamic.json")
    cli = cli_json("eval", AGENTS / "dynamic.json", "--env", DYNAMIC, "--seeds", "0..19", "--json")
    del cli["agent"], cli["env"]
    assert agent.evaluate(DYNAMIC, seeds="0..19") == cli


def test_ppo_model_evaluate_is_the_cli_document():
    model = tx.PpoModel.load(PPO50)
    cli = cli_json("eval", PPO50, "--env", STATIC50, "--seeds", "0..29", "--json")
    del cli["agent"], cli["env"]
    assert model.evaluate(STATIC50, seeds="0..29") == cli
    accuracy, mean_final_y, _ = python_eval_loop(model.act, STATIC50, range(30))
    assert (accuracy, mean_final_y) == (cli["accuracy"], cli["mean_final_y"])


def test_trace_equals_the_cli_trace(agent50, tmp_path):
    cli_file = tmp_path / "cli.json"
    run_cli("trace", AGENT50, "--env", STATIC50, "--seed", 3, "-o", cli_file)
    py_file = tmp_path / "python.json"
    trace = agent50.trace(STATIC50, seed=3, path=py_file)
    assert trace == json.loads(cli_file.read_text())
    assert list(trace) == list(json.loads(cli_file.read_text()))  # keys in the schema's order
    assert py_file.read_bytes() == cli_file.read_bytes()
    assert run_cli("trace", "--verify", py_file, AGENT50).startswith("identical")
    # The traced episode is the one ForestEnv plays with the agent's actions.
    env = tx.ForestEnv(STATIC50)
    obs, _ = env.reset(seed=3)
    for step in trace["steps"]:
        # Trace version 2 keeps the distances; the observation is distance / range, as the
        # simulator computes it.
        assert np.array_equal(obs, np.asarray(step["distances"]) / trace["env"]["lidar_range"])
        assert agent50.act(obs) == step["action"]
        obs, *_ = env.step(step["action"])


def test_why_equals_the_cli_why(agent50, tmp_path):
    trace_file = tmp_path / "trace.json"
    trace = agent50.trace(STATIC50, seed=5, path=trace_file)
    cli_default = cli_json("why", trace_file, AGENT50, "--json")
    assert agent50.why(trace) == cli_default
    assert agent50.why(trace_file) == cli_default
    cli_step = cli_json("why", trace_file, AGENT50, "--json", "--step", 17, "--fragile", 3)
    assert agent50.why(trace, step=17, fragile=3) == cli_step
    assert cli_step["step"] == 17 and len(cli_step["fragile_steps"]) == 3


def test_why_checks_its_inputs(agent50):
    trace = agent50.trace(STATIC50, seed=1)
    with pytest.raises(tx.ConfigError, match="step 5000 does not exist"):
        agent50.why(trace, step=5000)
    other = tx.Agent.load(AGENTS / "static100.json")
    with pytest.raises(tx.ConfigError, match="not this agent"):
        other.why(trace)
    broken = dict(trace, steps_taken=3)
    with pytest.raises(tx.ConfigError, match="steps_taken"):
        agent50.why(broken)
    with pytest.raises(TypeError, match="trace"):
        agent50.why([1, 2])


def test_stats_equals_the_cli_stats(agent50):
    cli = cli_json("stats", AGENT50, "--env", STATIC50, "--seeds", "0..4", "--json")
    assert agent50.stats(STATIC50, seeds="0..4") == cli


def test_render_trace_draws_the_traced_episode(agent50):
    trace = agent50.trace(STATIC50, seed=2)
    image = tx.render_trace(trace, step=10, width=250, height=300)
    assert image.shape == (300, 250, 3) and image.dtype == np.uint8
    assert not np.array_equal(image, tx.render_trace(trace, width=250, height=300))
