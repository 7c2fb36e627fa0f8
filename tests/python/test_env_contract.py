"""ForestEnv's contract: Gymnasium 1.x's reset/step types, shapes and semantics, and clear
Python exceptions (never a crash) for bad arguments."""

import json

import numpy as np
import pytest

import tpg_explain as tx
from conftest import AGENT50, DYNAMIC, ENVS, STATIC50

LEFT_FULL = 19  # "left 1.0 m/s": flies out of the area's left side (a collision)


def run_until_done(env, policy, seed=0):
    obs, info = env.reset(seed=seed)
    rewards = []
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        rewards.append(reward)
        if terminated or truncated:
            return obs, rewards, terminated, truncated, info


def test_reset_returns_float64_observation_and_info():
    env = tx.ForestEnv(STATIC50)
    obs, info = env.reset(seed=3)
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float64 and obs.shape == (72,)
    assert np.all((obs >= 0) & (obs <= 1))
    assert info == {"seed": 3, "step": 0, "time": 0.0, "x": 0.0, "y": 0.0, "vx": 0.0, "vy": 0.0,
                    "tpg_score": -22.0, "outcome": "running"}


def test_step_types_and_info():
    env = tx.ForestEnv(STATIC50)
    env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(5)
    assert obs.dtype == np.float64 and obs.shape == (72,)
    assert type(reward) is float and type(terminated) is bool and type(truncated) is bool
    assert not terminated and not truncated
    assert info["action"] == 5 and info["action_label"] == "fwd 0.6 m/s"
    assert info["step"] == 1 and info["outcome"] == "running"
    assert info["vy"] > 0 and info["y"] > 0 and info["x"] == 0.0
    assert env.action_labels[5] == "fwd 0.6 m/s" and len(env.action_labels) == 40


def test_spaces_have_gymnasium_fields():
    env = tx.ForestEnv(STATIC50)
    space = env.observation_space
    assert space.shape == (72,) and space.dtype == np.float64
    assert np.all(space.low == 0.0) and np.all(space.high == 1.0)
    assert env.action_space.n == 40
    obs, _ = env.reset(seed=0)
    assert space.contains(obs)
    assert env.action_space.contains(env.action_space.sample())


def test_reset_with_and_without_seed():
    env = tx.ForestEnv(STATIC50)
    a, info_a = env.reset(seed=7)
    b, info_b = env.reset(seed=7)
    assert np.array_equal(a, b) and info_a == info_b
    # Without a seed: the next forest of seed 7's stream, never an evaluation seed.
    _, first = env.reset()
    _, second = env.reset()
    assert first["seed"] >= 2**63 and second["seed"] >= 2**63 and first["seed"] != second["seed"]
    env.reset(seed=7)
    _, again = env.reset()
    assert again["seed"] == first["seed"]
    # An environment never seeded starts from seed 0.
    _, fresh = tx.ForestEnv(STATIC50).reset()
    assert fresh["seed"] == 0


def test_terminated_on_collision():
    env = tx.ForestEnv(STATIC50)
    _, rewards, terminated, truncated, info = run_until_done(env, lambda obs: LEFT_FULL)
    assert terminated and not truncated
    assert info["outcome"] == "collision" and rewards[-1] == -25.0


def test_terminated_on_goal(agent50):
    env = tx.ForestEnv(STATIC50)
    _, rewards, terminated, truncated, info = run_until_done(env, agent50.act, seed=0)
    assert terminated and not truncated
    assert info["outcome"] == "goal" and rewards[-1] == 100.0 and info["y"] >= 22


def test_truncated_at_max_steps():
    config = tx.forest_config(STATIC50)
    config["max_steps"] = 5
    env = tx.ForestEnv(config)
    _, rewards, terminated, truncated, info = run_until_done(env, lambda obs: 0)
    assert truncated and not terminated
    assert info["outcome"] == "truncation" and info["step"] == 5 and len(rewards) == 5


def test_tpg_reward_sums_to_the_tpg_score():
    config = tx.forest_config(STATIC50)
    config["max_steps"] = 30
    env = tx.ForestEnv(config, reward="tpg")
    _, rewards, _, truncated, info = run_until_done(env, lambda obs: 9)
    assert truncated and all(r == 0.0 for r in rewards[:-1])
    assert rewards[-1] == info["tpg_score"] == info["y"] - 22


def test_ppo_reward_doubles_backward_moves():
    env = tx.ForestEnv(STATIC50)
    env.reset(seed=0)
    _, reward, *_, info = env.step(29)  # "back 1.0 m/s"
    assert info["y"] < 0 and reward == 2 * info["y"]


def test_config_from_dict_equals_file():
    with open(STATIC50) as f:
        fields = json.load(f)
    a, _ = tx.ForestEnv(fields).reset(seed=4)
    b, _ = tx.ForestEnv(str(STATIC50)).reset(seed=4)
    assert np.array_equal(a, b)
    assert tx.ForestEnv({}).config == tx.forest_config(STATIC50)  # the defaults are the study's


def test_copy_false_returns_a_read_only_view():
    env = tx.ForestEnv(STATIC50, copy=False)
    obs, _ = env.reset(seed=0)
    kept = obs.copy()
    assert not obs.flags.writeable
    with pytest.raises(ValueError):
        obs[0] = 0.5
    obs2, *_ = env.step(9)
    assert obs2 is obs or np.shares_memory(obs2, obs)
    copied = tx.ForestEnv(STATIC50)
    ref, _ = copied.reset(seed=0)
    assert np.array_equal(kept, ref)
    assert obs.flags.writeable is False and ref.flags.writeable


def test_render_is_an_rgb_array_through_the_renderer():
    env = tx.ForestEnv(STATIC50, render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render(width=200, height=240)
    assert first.dtype == np.uint8 and first.shape == (240, 200, 3)
    for _ in range(20):
        env.step(9)
    later = env.render(width=200, height=240)
    assert not np.array_equal(first, later)  # the path and the UAV moved
    assert env.render().shape[2] == 3  # default size
    assert env.episode_actions == [9] * 20


def test_trees_are_the_forest_of_the_seed():
    env = tx.ForestEnv(STATIC50)
    env.reset(seed=0)
    trees = env.trees()
    assert trees.shape == (50, 4) and np.all(trees[:, 3] == 0) and np.all(np.diff(trees[:, 1]) >= 0)


# ---- bad arguments: Python exceptions with a message, never a crash ---------------------------

def test_bad_configs():
    with pytest.raises(tx.ConfigError, match="n_trees"):
        tx.ForestEnv({"n_trees": -1})
    with pytest.raises(tx.ConfigError, match="no_such_field"):
        tx.ForestEnv({"no_such_field": 1})
    with pytest.raises(tx.ConfigError, match="missing.json"):
        tx.ForestEnv("missing.json")
    with pytest.raises(TypeError, match="config"):
        tx.ForestEnv(42)
    with pytest.raises(ValueError, match="not JSON compliant|config"):
        tx.ForestEnv({"sim_step": float("nan")})
    assert issubclass(tx.ConfigError, ValueError)


def test_bad_constructor_arguments():
    with pytest.raises(ValueError, match="reward"):
        tx.ForestEnv(STATIC50, reward="sum")
    with pytest.raises(ValueError, match="render_mode"):
        tx.ForestEnv(STATIC50, render_mode="human")


def test_bad_step_and_reset_arguments():
    env = tx.ForestEnv(STATIC50)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)  # before reset
    env.reset(seed=0)
    with pytest.raises(ValueError, match="outside"):
        env.step(40)
    with pytest.raises(ValueError, match="outside"):
        env.step(-1)
    with pytest.raises(TypeError, match="integer"):
        env.step(1.5)
    with pytest.raises(TypeError, match="integer"):
        env.step("fwd")
    with pytest.raises(TypeError, match="integer"):
        env.step(np.zeros(3))
    assert env.step(np.int64(3))[4]["action"] == 3  # numpy integers are integers
    assert env.step(np.array(4))[4]["action"] == 4
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=2**64)
    with pytest.raises(TypeError, match="seed"):
        env.reset(seed=1.0)
    with pytest.raises(ValueError, match="unknown option"):
        env.reset(seed=0, options={"start": 3})
    with pytest.raises(TypeError, match="options"):
        env.reset(seed=0, options=[1])
    with pytest.raises(ValueError, match="below"):
        env.render(width=4, height=4)


def test_step_after_the_end_is_an_error():
    env = tx.ForestEnv(STATIC50)
    run_until_done(env, lambda obs: LEFT_FULL)
    with pytest.raises(RuntimeError, match="ended \\(collision\\).*reset"):
        env.step(0)
    env.reset()
    env.step(0)  # a new episode runs


def test_previous_scan_doubles_the_observation():
    """With "previous_scan" the observation is the scan, then the scan before it (the first one
    repeated after reset), and the spaces say so; the episode is the plain forest's."""
    env = tx.ForestEnv(ENVS / "dynamic_previous_scan.json")
    plain = tx.ForestEnv(DYNAMIC)
    assert env.observation_space.shape == (144,)
    obs, _ = env.reset(seed=4)
    first, _ = plain.reset(seed=4)
    assert obs.shape == (144,) and env.observation_space.contains(obs)
    assert np.array_equal(obs[:72], first) and np.array_equal(obs[72:], first)
    last = first
    for action in [9, 9, 19, 35, 9, 9]:
        obs, _, terminated, truncated, info = env.step(action)
        scan, _, _, _, plain_info = plain.step(action)
        assert np.array_equal(obs[:72], scan) and np.array_equal(obs[72:], last)
        assert info["x"] == plain_info["x"] and info["y"] == plain_info["y"]
        last = scan
        if terminated or truncated:
            break
    venv = tx.VectorForestEnv(ENVS / "dynamic_previous_scan.json", 2)
    assert venv.single_observation_space.shape == (144,)
    assert venv.reset(seed=1)[0].shape == (2, 144)


def test_sector_minima_follow_the_scan():
    """With "lidar_sector_minima": 12 the observation is the scan, then the minimum of each
    sector of six beams; the episode is the plain forest's."""
    env = tx.ForestEnv(ENVS / "dynamic_sectors.json")
    plain = tx.ForestEnv(DYNAMIC)
    assert env.observation_space.shape == (84,)
    obs, _ = env.reset(seed=4)
    scan, _ = plain.reset(seed=4)
    for action in [None, 9, 9, 19, 35, 9, 9]:
        if action is not None:
            obs, _, terminated, truncated, info = env.step(action)
            scan, _, _, _, plain_info = plain.step(action)
            assert info["x"] == plain_info["x"] and info["y"] == plain_info["y"]
        assert obs.shape == (84,) and env.observation_space.contains(obs)
        assert np.array_equal(obs[:72], scan)
        assert np.array_equal(obs[72:], scan.reshape(12, 6).min(axis=1))
        if action is not None and (terminated or truncated):
            break
    venv = tx.VectorForestEnv(ENVS / "dynamic_sectors.json", 2)
    assert venv.reset(seed=1)[0].shape == (2, 84)
