"""VectorForestEnv: batched steps equal n single environments (autoreset included), at any
thread count, with Gymnasium 1.x's next-step autoreset and vector info layout."""

import numpy as np
import pytest

import tpg_explain as tx
from conftest import DYNAMIC, STATIC50

INFO_KEYS = ["seed", "step", "time", "x", "y", "vx", "vy", "tpg_score", "outcome"]


def short_config(path, max_steps):
    config = tx.forest_config(path)
    config["max_steps"] = max_steps
    return config


def test_shapes_and_dtypes():
    venv = tx.VectorForestEnv(STATIC50, 8)
    obs, info = venv.reset()
    assert obs.shape == (8, 72) and obs.dtype == np.float64
    assert info["seed"].tolist() == list(range(8))
    obs, rewards, terminated, truncated, info = venv.step(np.zeros(8, dtype=np.int64))
    assert obs.shape == (8, 72) and obs.dtype == np.float64
    assert rewards.shape == (8,) and rewards.dtype == np.float64
    assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
    assert info["outcome"].dtype == object and info["outcome"][0] == "running"
    assert info["action_label"][0] == "fwd 0.1 m/s" and info["_action"].all()
    assert venv.num_envs == 8 and venv.single_observation_space.shape == (72,)
    assert venv.observation_space.shape == (8, 72) and venv.single_action_space.n == 40
    assert venv.action_space.shape == (8,)
    venv.step([1] * 8)  # a list of ints is an array of ints


def test_reset_seeds():
    venv = tx.VectorForestEnv(STATIC50, 3, seeds=[10, 20, 30])
    _, info = venv.reset()
    assert info["seed"].tolist() == [10, 20, 30]
    _, info = venv.reset(seed=5)
    assert info["seed"].tolist() == [5, 6, 7]
    _, info = venv.reset(seed=[1, 1, 2])
    assert info["seed"].tolist() == [1, 1, 2]
    _, info = venv.reset()  # each stream's next forest
    assert all(s >= 2**63 for s in info["seed"].tolist())


@pytest.mark.parametrize("threads", [1, 3])
@pytest.mark.parametrize("path,reward", [(STATIC50, "ppo"), (DYNAMIC, "tpg")])
def test_equals_n_single_envs(path, reward, threads):
    n, steps = 6, 600
    config = short_config(path, 120)  # truncations, and collisions from fast flights
    seeds = [3, 1, 4, 1, 5, 9]
    venv = tx.VectorForestEnv(config, n, seeds=seeds, reward=reward, threads=threads)
    singles = [tx.ForestEnv(config, reward=reward) for _ in range(n)]
    vobs, vinfo = venv.reset()
    for i, env in enumerate(singles):
        obs, info = env.reset(seed=seeds[i])
        assert np.array_equal(vobs[i], obs)
        assert all(vinfo[k][i] == info[k] for k in INFO_KEYS)
    rng = np.random.default_rng(0)
    pending = [False] * n
    outcomes = set()
    for _ in range(steps):
        actions = rng.choice([9, 9, 9, 19, 39], size=n)  # mostly full speed ahead
        vobs, vrew, vterm, vtrunc, vinfo = venv.step(actions)
        for i, env in enumerate(singles):
            if pending[i]:  # next-step autoreset: the action is ignored
                obs, info = env.reset()
                reward, terminated, truncated = 0.0, False, False
                assert not vinfo["_action"][i] and vinfo["action"][i] == -1
                assert vinfo["action_label"][i] is None
            else:
                obs, reward, terminated, truncated, info = env.step(actions[i])
                assert vinfo["_action"][i] and vinfo["action"][i] == actions[i]
                assert vinfo["action_label"][i] == info["action_label"]
            assert np.array_equal(vobs[i], obs)
            assert (vrew[i], vterm[i], vtrunc[i]) == (reward, terminated, truncated)
            assert all(vinfo[k][i] == info[k] for k in INFO_KEYS)
            pending[i] = terminated or truncated
            outcomes.add(info["outcome"])
    assert {"collision", "truncation"} <= outcomes


def test_threads_do_not_change_results():
    config = short_config(STATIC50, 100)
    runs = []
    for threads in (1, 2, 4):
        venv = tx.VectorForestEnv(config, 16, threads=threads)
        assert venv.threads == threads
        venv.reset(seed=100)
        rng = np.random.default_rng(1)
        trajectory = []
        for _ in range(300):
            obs, rewards, *_ = venv.step(rng.integers(0, 40, size=16))
            trajectory.append((obs.copy(), rewards))
        runs.append(trajectory)
    for other in runs[1:]:
        for (a, ra), (b, rb) in zip(runs[0], other):
            assert np.array_equal(a, b) and np.array_equal(ra, rb)


def test_copy_false_reuses_one_read_only_buffer():
    venv = tx.VectorForestEnv(STATIC50, 4, copy=False)
    obs, info = venv.reset()
    assert not obs.flags.writeable and not info["x"].flags.writeable
    obs2, rewards, terminated, _, info2 = venv.step(np.full(4, 9))
    assert np.shares_memory(obs, obs2) and np.shares_memory(info["y"], info2["y"])
    assert not rewards.flags.writeable and not terminated.flags.writeable
    rewards_before = rewards.copy()
    for _ in range(3):  # backward: the same buffer, new values
        _, rewards2, *_ = venv.step(np.full(4, 29))
    assert np.shares_memory(rewards, rewards2) and (rewards2 < 0).all() and (rewards_before > 0).all()
    copied = tx.VectorForestEnv(STATIC50, 4)
    a, _ = copied.reset()
    b, *_ = copied.step(np.full(4, 9))
    assert not np.shares_memory(a, b) and a.flags.writeable


def test_bad_arguments():
    with pytest.raises(ValueError, match="at least 1"):
        tx.VectorForestEnv(STATIC50, 0)
    with pytest.raises(ValueError, match="threads"):
        tx.VectorForestEnv(STATIC50, 2, threads=0)
    with pytest.raises(ValueError, match="2 seeds for 3"):
        tx.VectorForestEnv(STATIC50, 3, seeds=[1, 2])
    with pytest.raises(TypeError):
        tx.VectorForestEnv(STATIC50, -1)
    venv = tx.VectorForestEnv(STATIC50, 3)
    with pytest.raises(RuntimeError, match="reset"):
        venv.step([0, 0, 0])
    venv.reset()
    with pytest.raises(ValueError, match="shape \\(3,\\)"):
        venv.step([0, 0])
    with pytest.raises(ValueError, match="shape \\(3,\\)"):
        venv.step(np.zeros((3, 1), dtype=np.int64))
    with pytest.raises(TypeError, match="integer"):
        venv.step(np.zeros(3))
    with pytest.raises(TypeError, match="integer"):
        venv.step(["a", "b", "c"])
    with pytest.raises(ValueError, match="actions\\[1\\]: 40"):
        venv.step([0, 40, 0])
    with pytest.raises(ValueError, match="range"):
        venv.step(np.array([0, 2**63 + 1, 0], dtype=np.uint64))
    with pytest.raises(ValueError, match="2 seeds for 3"):
        venv.reset(seed=[1, 2])
    with pytest.raises(ValueError, match="2\\*\\*64"):
        venv.reset(seed=2**64 - 2)
    # A rejected step changes nothing: the batch continues as if it had not been called.
    obs, *_ = venv.step(np.array([1, 2, 3], dtype=np.int32))
    ref = tx.VectorForestEnv(STATIC50, 3)
    ref.reset()
    ref_obs, *_ = ref.step([1, 2, 3])
    assert np.array_equal(obs, ref_obs)
